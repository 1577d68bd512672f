#pragma once
// Internal to io/vtk_xml.cpp and io/pvd.cpp (not installed: cmake/install.cmake): the bits of
// XML text both VTK XML writers share.
#include <string>

namespace bubbles::io::detail {

/// True on a little-endian host (the `byte_order` the writers declare). Never throws.
bool host_is_little_endian();

/// `s` with the five XML special characters replaced by their entities, for attribute values.
/// Never throws but bad_alloc; thread-safe.
std::string xml_escape(const std::string& s);

}  // namespace bubbles::io::detail
