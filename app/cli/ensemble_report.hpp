// report.md of an ensemble: what a researcher pastes into a notebook or a paper's
// supplement. It states the command that makes the folder, the commit the program
// was built from and the machine; the summary and the seeds as tables; the plots
// (ensemble_plots.hpp) embedded with their captions; and the scene as TOML.
// Written with the tables whenever an ensemble is complete, from the members'
// results, so a resumed ensemble's report is the uninterrupted one's (the wall
// time of the run that finished it aside).
#pragma once

#include <string>
#include <vector>

#include "granular/ensemble.hpp"
#include "render/ensemble_plots.hpp"

namespace granular::app {

struct ReportInputs {
  std::string command;    // the command line that makes (or continues) this folder
  std::string scene_name, scene_toml;
  std::vector<MemberResult> members;     // in table order
  std::vector<EnsembleSummary> sizes;    // one per size
  std::vector<render::EnsemblePlot> plots;
  std::string plots_missing;             // why there are no plots ("" when drawn)
  double tolerance = 0.0;
  std::vector<double> dnu;
  double wall_seconds = 0.0;  // of the run that completed the ensemble
};

std::string ensemble_report(const ReportInputs& in);

}  // namespace granular::app
