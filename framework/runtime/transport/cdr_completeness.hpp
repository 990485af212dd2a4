#pragma once
/// @file
/// Whether Cyclone DDS 0.10.2 (Debian 12) can read a validated XCDR2 sample without aborting.
/// Its reader fills the members an appendable struct's DHEADER leaves out with defaults, and that
/// code aborts the process when such a member is itself a delimited struct (or holds one): an
/// `ObjectPose target` cut from a `Scene`. Upstream fixed it in 2023 (cyclonedds PR 1560, found
/// by OSS-Fuzz). Such a sample comes only from a corrupt file or an older version of the type,
/// so ReadCdr (cdr_stream.hpp) refuses it; this walk finds it before Cyclone reads it.
#include <cstdint>

namespace ambidex::transport::internal {

/// Walks `data` (size bytes of XCDR2 already normalized by dds_stream_normalize_data, in native
/// byte order) along the type's `ops` as Cyclone's reader would. Returns false when a delimited
/// struct omits a member whose default Cyclone 0.10.2 cannot construct.
bool CycloneCanRead(const char* data, std::uint32_t size, const std::uint32_t* ops);

/// Whether some valid sample of the type at `ops` fails CycloneCanRead: a delimited struct in it
/// has a member whose default Cyclone 0.10.2 cannot construct. Only such types need the check.
bool SomeSampleCycloneCannotRead(const std::uint32_t* ops);

}  // namespace ambidex::transport::internal
