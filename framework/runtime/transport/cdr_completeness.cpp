#include "framework/runtime/transport/cdr_completeness.hpp"

#include <dds/dds.h>

#include <cstring>

namespace ambidex::transport::internal {
namespace {

bool IsPrimitive(std::uint32_t type) {
  return type <= DDS_OP_VAL_8BY || type == DDS_OP_VAL_BLN;
}

/// The ops after the member at `ops` (Cyclone's dds_stream_skip_adr).
const std::uint32_t* SkipMember(std::uint32_t insn, const std::uint32_t* ops) {
  const std::uint32_t type = DDS_OP_TYPE(insn);
  const std::uint32_t sub = DDS_OP_SUBTYPE(insn);
  switch (type) {
    case DDS_OP_VAL_BST:
    case DDS_OP_VAL_ENU:
      return ops + 3;
    case DDS_OP_VAL_BMK:
      return ops + 4;
    case DDS_OP_VAL_SEQ:
    case DDS_OP_VAL_BSQ: {
      const std::uint32_t bound = type == DDS_OP_VAL_BSQ ? 1 : 0;
      if (sub == DDS_OP_VAL_BST || sub == DDS_OP_VAL_ENU) return ops + 3 + bound;
      if (sub == DDS_OP_VAL_BMK) return ops + 4 + bound;
      if (IsPrimitive(sub) || sub == DDS_OP_VAL_STR) return ops + 2 + bound;
      const std::uint32_t jmp = DDS_OP_ADR_JMP(ops[3 + bound]);
      return ops + (jmp ? jmp : 4 + bound);
    }
    case DDS_OP_VAL_ARR: {
      if (sub == DDS_OP_VAL_ENU) return ops + 4;
      if (sub == DDS_OP_VAL_BST || sub == DDS_OP_VAL_BMK) return ops + 5;
      if (IsPrimitive(sub) || sub == DDS_OP_VAL_STR) return ops + 3;
      const std::uint32_t jmp = DDS_OP_ADR_JMP(ops[3]);
      return ops + (jmp ? jmp : 5);
    }
    case DDS_OP_VAL_UNI: {
      const std::uint32_t jmp = DDS_OP_ADR_JMP(ops[3]);
      return ops + (jmp ? jmp : 4);
    }
    case DDS_OP_VAL_EXT: {
      const std::uint32_t jmp = DDS_OP_ADR_JMP(ops[2]);
      return ops + (jmp ? jmp : 3);
    }
    default:
      return ops + 2;  // primitives and strings
  }
}

bool DefaultAborts(const std::uint32_t* ops, int depth);

/// Whether constructing the default of the struct at `ops` reaches a delimited header.
bool StructDefaultAborts(const std::uint32_t* ops, int depth) {
  if (depth > 32) return true;
  if (DDS_OP(ops[0]) == DDS_OP_DLC || DDS_OP(ops[0]) == DDS_OP_PLC) return true;
  for (std::uint32_t insn; (insn = *ops) != DDS_OP_RTS;) {
    if (DDS_OP(insn) == DDS_OP_JSR) {
      if (StructDefaultAborts(ops + DDS_OP_JUMP(insn), depth + 1)) return true;
      ++ops;
    } else if (DDS_OP(insn) == DDS_OP_ADR) {
      if (DefaultAborts(ops, depth + 1)) return true;
      ops = SkipMember(insn, ops);
    } else {
      return true;
    }
  }
  return false;
}

/// Whether Cyclone 0.10.2's default for the missing member at `ops` aborts (or, for an array of
/// strings, reads through a null pointer).
bool DefaultAborts(const std::uint32_t* ops, int depth) {
  const std::uint32_t insn = ops[0];
  const std::uint32_t type = DDS_OP_TYPE(insn);
  const std::uint32_t sub = DDS_OP_SUBTYPE(insn);
  if (type == DDS_OP_VAL_EXT) return StructDefaultAborts(ops + DDS_OP_ADR_JSR(ops[2]), depth);
  if (type == DDS_OP_VAL_UNI) return true;
  if (type == DDS_OP_VAL_ARR) {
    if (sub == DDS_OP_VAL_STR) return true;
    if (!IsPrimitive(sub) && sub != DDS_OP_VAL_ENU && sub != DDS_OP_VAL_BST &&
        sub != DDS_OP_VAL_BMK)
      return StructDefaultAborts(ops + DDS_OP_ADR_JSR(ops[3]), depth);
  }
  return false;  // primitives, strings, sequences (length 0)
}

/// The ops of the struct that a struct-valued member (or the elements of a sequence or array of
/// structs) at `ops` reads, or nullptr.
const std::uint32_t* MemberStructOps(std::uint32_t insn, const std::uint32_t* ops) {
  const std::uint32_t type = DDS_OP_TYPE(insn);
  const std::uint32_t sub = DDS_OP_SUBTYPE(insn);
  if (type == DDS_OP_VAL_EXT) return ops + DDS_OP_ADR_JSR(ops[2]);
  const bool collection =
      type == DDS_OP_VAL_SEQ || type == DDS_OP_VAL_BSQ || type == DDS_OP_VAL_ARR;
  if (!collection || IsPrimitive(sub) || sub == DDS_OP_VAL_ENU || sub == DDS_OP_VAL_BMK ||
      sub == DDS_OP_VAL_STR || sub == DDS_OP_VAL_BST)
    return nullptr;
  const std::uint32_t bound = type == DDS_OP_VAL_BSQ ? 1 : 0;
  return ops + DDS_OP_ADR_JSR(ops[3 + bound]);
}

/// Whether a delimited struct reachable from the struct at `ops` has a member whose default
/// aborts (unions and parameter lists count as such: these types use neither).
bool TypeHasAbortingDefault(const std::uint32_t* ops, int depth) {
  if (depth > 32 || DDS_OP(ops[0]) == DDS_OP_PLC) return true;
  const bool delimited = DDS_OP(ops[0]) == DDS_OP_DLC;
  if (delimited) ++ops;
  for (std::uint32_t insn; (insn = *ops) != DDS_OP_RTS;) {
    if (DDS_OP(insn) == DDS_OP_JSR) {
      if (TypeHasAbortingDefault(ops + DDS_OP_JUMP(insn), depth + 1)) return true;
      ++ops;
      continue;
    }
    if (DDS_OP(insn) != DDS_OP_ADR || DDS_OP_TYPE(insn) == DDS_OP_VAL_UNI) return true;
    if (delimited && DefaultAborts(ops, depth + 1)) return true;
    const std::uint32_t* member = MemberStructOps(insn, ops);
    if (member != nullptr && TypeHasAbortingDefault(member, depth + 1)) return true;
    ops = SkipMember(insn, ops);
  }
  return false;
}

/// The positions of Cyclone's reader over normalized XCDR2 data.
class Walker {
 public:
  explicit Walker(const char* data) : data_(data) {}

  /// Walks a struct's ops; false when the data is not what the ops say or a default aborts.
  bool Struct(std::uint32_t& off, std::uint32_t end, const std::uint32_t* ops, int depth) {
    if (depth > 32) return false;
    for (std::uint32_t insn; (insn = *ops) != DDS_OP_RTS;) {
      switch (DDS_OP(insn)) {
        case DDS_OP_ADR:
          if ((ops = Member(insn, off, end, ops, depth)) == nullptr) return false;
          break;
        case DDS_OP_JSR:
          if (!Struct(off, end, ops + DDS_OP_JUMP(insn), depth + 1)) return false;
          ++ops;
          break;
        case DDS_OP_DLC:
          if ((ops = Delimited(off, end, ops, depth)) == nullptr) return false;
          break;
        default:
          return false;  // parameter lists (@mutable): not used by these types
      }
    }
    return true;
  }

 private:
  bool U32(std::uint32_t& off, std::uint32_t end, std::uint32_t& value) const {
    off = (off + 3u) & ~3u;
    if (off > end || end - off < 4) return false;
    std::memcpy(&value, data_ + off, 4);
    off += 4;
    return true;
  }
  bool Skip(std::uint32_t& off, std::uint32_t end, std::uint32_t align, std::uint64_t bytes) const {
    off = (off + align - 1) & ~(align - 1);
    if (off > end || end - off < bytes) return false;
    off += static_cast<std::uint32_t>(bytes);
    return true;
  }
  /// Size and alignment of one element of a primitive (or enum / bitmask) type.
  static std::uint32_t ElementSize(std::uint32_t type, std::uint32_t insn) {
    switch (type) {
      case DDS_OP_VAL_BLN:
      case DDS_OP_VAL_1BY:
        return 1;
      case DDS_OP_VAL_2BY:
        return 2;
      case DDS_OP_VAL_4BY:
        return 4;
      case DDS_OP_VAL_8BY:
        return 8;
      default:
        return DDS_OP_TYPE_SZ(insn);  // enum, bitmask
    }
  }
  static std::uint32_t Align(std::uint32_t size) { return size > 4 ? 4 : size; }  // XCDR2

  bool Strings(std::uint32_t& off, std::uint32_t end, std::uint32_t n) const {
    for (std::uint32_t i = 0; i < n; ++i) {
      std::uint32_t length = 0;
      if (!U32(off, end, length) || !Skip(off, end, 1, length)) return false;
    }
    return true;
  }

  /// A sequence or an array of `n` elements of subtype `sub`; `elements` are its element ops.
  bool Elements(std::uint32_t& off, std::uint32_t end, std::uint32_t insn, std::uint32_t sub,
                std::uint32_t n, const std::uint32_t* element_ops, int depth) {
    if (IsPrimitive(sub) || sub == DDS_OP_VAL_ENU || sub == DDS_OP_VAL_BMK) {
      const std::uint32_t size = ElementSize(sub, insn);
      return size > 0 && Skip(off, end, Align(size), std::uint64_t{size} * n);
    }
    if (sub == DDS_OP_VAL_STR || sub == DDS_OP_VAL_BST) return Strings(off, end, n);
    for (std::uint32_t i = 0; i < n; ++i)
      if (!Struct(off, end, element_ops, depth + 1)) return false;
    return true;
  }

  const std::uint32_t* Collection(std::uint32_t insn, std::uint32_t& off, std::uint32_t end,
                                  const std::uint32_t* ops, int depth) {
    const std::uint32_t type = DDS_OP_TYPE(insn);
    const std::uint32_t sub = DDS_OP_SUBTYPE(insn);
    const bool array = type == DDS_OP_VAL_ARR;
    std::uint32_t inner_end = end;
    const bool dheader = !IsPrimitive(sub);
    if (dheader) {
      std::uint32_t bytes = 0;
      if (!U32(off, end, bytes) || bytes > end - off) return nullptr;
      inner_end = off + bytes;
    }
    std::uint32_t n = 0;
    if (array) {
      n = ops[2];
    } else if (!U32(off, inner_end, n)) {
      return nullptr;
    }
    const std::uint32_t* element_ops = MemberStructOps(insn, ops);
    if (n > 0 && !Elements(off, inner_end, insn, sub, n, element_ops, depth)) return nullptr;
    if (dheader) off = inner_end;
    return SkipMember(insn, ops);
  }

  const std::uint32_t* Member(std::uint32_t insn, std::uint32_t& off, std::uint32_t end,
                              const std::uint32_t* ops, int depth) {
    if (DDS_OP_FLAGS(insn) & DDS_OP_FLAG_OPT) {  // a present flag before an optional member
      if (!Skip(off, end, 1, 1)) return nullptr;
      if (data_[off - 1] == 0) return SkipMember(insn, ops);
    }
    const std::uint32_t type = DDS_OP_TYPE(insn);
    switch (type) {
      case DDS_OP_VAL_STR:
      case DDS_OP_VAL_BST:
        return Strings(off, end, 1) ? SkipMember(insn, ops) : nullptr;
      case DDS_OP_VAL_SEQ:
      case DDS_OP_VAL_BSQ:
      case DDS_OP_VAL_ARR:
        return Collection(insn, off, end, ops, depth);
      case DDS_OP_VAL_EXT: {
        const std::uint32_t* target = ops + DDS_OP_ADR_JSR(ops[2]);
        if ((DDS_OP_FLAGS(insn) & DDS_OP_FLAG_BASE) && target[0] == DDS_OP_DLC) ++target;
        return Struct(off, end, target, depth + 1) ? SkipMember(insn, ops) : nullptr;
      }
      case DDS_OP_VAL_UNI:
        return nullptr;  // not used by these types
      default: {
        const std::uint32_t size = ElementSize(type, insn);
        return size > 0 && Skip(off, end, Align(size), size) ? SkipMember(insn, ops) : nullptr;
      }
    }
  }

  const std::uint32_t* Delimited(std::uint32_t& off, std::uint32_t end, const std::uint32_t* ops,
                                 int depth) {
    std::uint32_t bytes = 0;
    if (!U32(off, end, bytes) || bytes > end - off) return nullptr;
    const std::uint32_t struct_end = off + bytes;
    ++ops;  // the DLC
    std::uint32_t insn;
    while ((insn = *ops) != DDS_OP_RTS) {
      if (DDS_OP(insn) == DDS_OP_JSR) {
        if (!Struct(off, struct_end, ops + DDS_OP_JUMP(insn), depth + 1)) return nullptr;
        ++ops;
      } else if (off < struct_end) {
        if ((ops = Member(insn, off, struct_end, ops, depth)) == nullptr) return nullptr;
      } else {  // a member the data leaves out: Cyclone constructs its default
        if (DefaultAborts(ops, depth)) return nullptr;
        ops = SkipMember(insn, ops);
      }
    }
    off = struct_end;
    return ops;
  }

  const char* data_;
};

}  // namespace

bool CycloneCanRead(const char* data, std::uint32_t size, const std::uint32_t* ops) {
  std::uint32_t off = 0;
  return Walker(data).Struct(off, size, ops, 0);
}

bool SomeSampleCycloneCannotRead(const std::uint32_t* ops) {
  return TypeHasAbortingDefault(ops, 0);
}

}  // namespace ambidex::transport::internal
