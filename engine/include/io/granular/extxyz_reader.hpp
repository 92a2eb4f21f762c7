// Reading one extended-XYZ frame back: a state written by `granular run
// --trajectory`, the GUI's Export frame, or any writer that follows the same
// layout (ASE's, for a frame with a diagonal cell) — what `granular moduli
// --configuration` measures.
//
//   N
//   Lattice="W 0 0 0 Ly 0 0 0 1" Origin="0 ylo z" pbc="T T F" Properties=... k_n=1 ...
//   one line per particle, the columns Properties names
//
// The cell: x in [0, W), y in [ylo, ylo + Ly); pbc "T T F" is a periodic box,
// "T F F" walls, whose rows are the particles of kind bottom and top (their
// radius the wall radius, the cell's edges their outer edges). Properties must
// hold pos:R:3 (or 2) and radius:R:1; velo, mass and kind (free, bottom, top;
// or a type 1, 2, 3) are optional. The contact law comes from k_n, gamma_n and
// non_attractive in the comment line (defaults 1, 0, F).
#pragma once

#include <string>
#include <string_view>

#include "granular/contact_law.hpp"
#include "granular/state.hpp"

namespace granular {

struct ExtXyzFrame {
  State state;  // free grains first, then wall particles (relative order kept)
  Box box;
  ContactLaw law;
  bool has_mass = false;      // false: masses 0, for the caller's mass rule
  bool has_velocity = false;
  bool relaxed = false;       // the writer's relaxed=T
  long long step = 0;
  double time = 0.0;
};

// Throws Error(Input) naming the file, the line and what is wrong with it: no
// cell (Lattice), a cell that is not diagonal, a missing column, a bad number, a
// count that does not match, more than one frame.
ExtXyzFrame read_extxyz_frame(const std::string& path);
ExtXyzFrame parse_extxyz_frame(std::string_view text, const std::string& source_name);

}  // namespace granular
