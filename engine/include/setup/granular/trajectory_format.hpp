// The file format of trajectory frames, the one setting trajectory.hpp needs, in a
// header of its own (with its names) so that trajectory.hpp need not include the
// whole settings model.
#pragma once

#include "granular/enum_names.hpp"

namespace granular {

// The file format of trajectory frames (trajectory_formats.hpp).
enum class TrajectoryFormat { ExtXyz, Vtk };

inline constexpr EnumName<TrajectoryFormat> kTrajectoryFormatNames[] = {
    {TrajectoryFormat::ExtXyz, "extxyz", "extxyz"},
    {TrajectoryFormat::Vtk, "vtk", "vtk"},
};
template <>
inline constexpr std::span<const EnumName<TrajectoryFormat>> enum_names<TrajectoryFormat>{kTrajectoryFormatNames};

}  // namespace granular
