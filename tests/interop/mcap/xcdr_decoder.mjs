// A decoder of XCDR1 / XCDR2 (DDS-XTypes 1.3, section 7.4) driven only by the message definitions
// that @foxglove/omgidl-parser makes of a schema's IDL, on @foxglove/cdr's reader. It follows the
// specification where @foxglove/omgidl-serialization 1.0.3 does not: in XCDR2 a sequence or an
// array whose elements are not primitive (strings, enums, structs) starts with a DHEADER, as
// Cyclone DDS writes it. Final and appendable structs only (this project has no mutable types).
import { CdrReader } from "@foxglove/cdr";

const primitive = {
  bool: (r) => r.uint8() !== 0,
  int8: (r) => r.int8(),
  uint8: (r) => r.uint8(),
  int16: (r) => r.int16(),
  uint16: (r) => r.uint16(),
  int32: (r) => r.int32(),
  uint32: (r) => r.uint32(),
  int64: (r) => r.int64(),
  uint64: (r) => r.uint64(),
  float32: (r) => r.float32(),
  float64: (r) => r.float64(),
};

export class XcdrDecoder {
  /** @param {Array<object>} definitions what parseIDL returned for the schema */
  constructor(definitions) {
    this.definitions = new Map(definitions.map((d) => [d.name, d]));
  }

  /** Decodes `data` (with its encapsulation header) as a `typeName`. */
  decode(typeName, data) {
    const reader = new CdrReader(data);
    this.xcdr2 = reader.isCDR2;
    return this.struct(typeName, reader);
  }

  struct(typeName, r) {
    const def = this.definitions.get(typeName);
    if (def === undefined || def.aggregatedKind !== "struct")
      throw new Error(`${typeName}: not a struct of the schema`);
    if (def.annotations?.mutable !== undefined) throw new Error(`${typeName}: mutable types are not supported`);
    const appendable = def.annotations?.final === undefined;
    const end = this.xcdr2 && appendable ? r.dHeader() + r.decodedBytes : undefined;
    const out = {};
    for (const field of def.definitions) {
      if (field.isConstant === true) continue;
      out[field.name] = this.field(field, r);
    }
    if (end !== undefined) r.seekTo(end);  // members appended by a newer writer are skipped
    return out;
  }

  /** Whether a member of this type is primitive in the XTypes sense (no DHEADER in XCDR2). */
  isPrimitive(field) {
    return !field.isComplex && field.enumType === undefined && field.type in primitive;
  }

  element(field, r) {
    if (field.isComplex) return this.struct(field.type, r);
    if (field.type === "string") return r.string();
    const read = primitive[field.type];
    if (read === undefined) throw new Error(`unsupported type ${field.type}`);
    return read(r);
  }

  field(field, r) {
    if (field.isArray !== true) return this.element(field, r);
    if (this.xcdr2 && !this.isPrimitive(field)) r.dHeader();
    const lengths = field.arrayLengths ?? [r.sequenceLength()];
    const read = (depth) => {
      const out = [];
      for (let i = 0; i < lengths[depth]; ++i)
        out.push(depth + 1 < lengths.length ? read(depth + 1) : this.element(field, r));
      return out;
    };
    return read(0);
  }
}
