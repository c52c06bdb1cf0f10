#pragma once
// Packings from outside (design.md, stage `packing`: import): plain text tables and LAMMPS
// dump files. Both validate the result (validate_packing) and throw InputError naming the
// file and line.
#include <optional>
#include <string>

#include "core/packing.h"

namespace forcechain::io {

/// One particle per line, `x y r` (2D) or `x y z r` (3D), separated by whitespace and/or
/// commas. '#' starts a comment; blank lines are skipped. The first line may be a header of
/// names: if it names the columns (x, y, z, r or radius, d or diameter, and optionally id and
/// label/type), columns are taken by name and may be in any order with extra ones ignored;
/// otherwise the positional layout applies.
/// The box is `box` if given, else the particles' bounding box [min(c − r), max(c + r)],
/// not periodic.
template <int dim>
Packing<dim> read_packing_csv(const std::string& path, std::optional<Box<dim>> box = std::nullopt);

/// The last frame of a LAMMPS text dump (`dump ... custom ... id type x y z radius`): the box
/// from `ITEM: BOX BOUNDS` (orthogonal only; "pp" → periodic), particles from
/// `ITEM: ATOMS ...` with columns located by name: x/xu/xs (scaled), radius or diameter,
/// optional id (→ Packing::id, particles sorted by id) and type (→ Packing::label).
/// Unwrapped coordinates on periodic axes are wrapped into the box.
Packing<3> read_lammps_dump(const std::string& path);

}  // namespace forcechain::io
