// Configurations as CSV, so users can bring their own packings (README, Input files).
//
//   # comment lines and blank lines are skipped
//   x,y,radius,vx,vy,mass,kind
//   1.25,0.75,0.5,0,0,1,free
//
// A header row is required; x, y and radius are required columns, vx, vy, mass and
// kind optional, in any order. kind is free, bottom or top (a wall particle of the
// bottom or top row); without a kind column every row is a free grain.
#pragma once

#include <iosfwd>
#include <string>

#include "granular/state.hpp"

namespace granular {

struct ConfigurationFile {
  State state;  // free grains first, then wall particles (relative order kept)
  bool has_velocity = false, has_mass = false, has_kind = false;
};

// Header row required; columns x, y, radius required, vx, vy, mass, kind optional, any order;
// kind values: free, bottom, top. Blank lines and lines starting with '#' are skipped.
// Without a mass column mass and inv_mass stay 0 (the caller applies its mass rule);
// with one, inv_mass = 1 / mass. A missing vx or vy column leaves that component 0
// (has_velocity is set when either is present). Forces are 0.
// Throws granular::Error(ErrorKind::Input) naming the file, line, column and value.
ConfigurationFile read_configuration(const std::string& path);
ConfigurationFile parse_configuration(std::istream& in, const std::string& source_name);

// Writes header x,y,radius,vx,vy,mass,kind and one row per particle in State order,
// numbers with %.17g so a read gives the same bits back.
void write_configuration(const std::string& path, const State& s);  // throws ErrorKind::Output if not writable
void write_configuration(std::ostream& out, const State& s);

}  // namespace granular
