#pragma once
/// Spheres as a VTK XML unstructured grid (.vtu), the file ParaView opens (File > Open, then the Point
/// Gaussian representation scaled by `radius` shows the spheres).
#include <ostream>
#include <string>

#include "render/sphere_set.hpp"

namespace ballast::render {

/// Writes `spheres` as one VTK_VERTEX cell per sphere centre, ASCII, with point data radius (m), body_id,
/// velocity (m/s, 3 components), speed (m/s) and size (sieve size, m). Format: "VTK File Formats", Kitware,
/// section "XML File Formats" (VTKFile type="UnstructuredGrid" version 0.1).
void write_vtu(std::ostream& out, const SphereSet& spheres);

/// write_vtu to a file, written aside and renamed so that it appears complete or not at all. Throws
/// std::runtime_error naming the path when it cannot be written.
void write_vtu_file(const std::string& path, const SphereSet& spheres);

}  // namespace ballast::render
