// The command line's protocols from Python: run (the sweep, row by row, as
// `granular run` records it), jam (the finder, as `granular jam` runs it) and
// ensemble (members run in parallel, as `granular ensemble` runs them).
#include <fmt/format.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "bindings.hpp"
#include "granular/ensemble.hpp"
#include "granular/error.hpp"
#include "granular/experiment.hpp"
#include "granular/jamming.hpp"
#include "granular/nu_c.hpp"

namespace granular::python {
namespace {

// Rows as columns: {CSV name: numpy array}.
py::dict columns(const std::vector<Measurement>& rows) {
  py::dict out;
  for (const MeasurementField& f : measurement_fields()) {
    if (f.kind == MeasurementField::Kind::Integer) {
      py::array_t<long long> a(static_cast<py::ssize_t>(rows.size()));
      auto v = a.mutable_unchecked<1>();
      for (std::size_t k = 0; k < rows.size(); ++k) v(k) = rows[k].*f.integer;
      out[f.name] = a;
    } else {
      py::array_t<double> a(static_cast<py::ssize_t>(rows.size()));
      auto v = a.mutable_unchecked<1>();
      for (std::size_t k = 0; k < rows.size(); ++k) v(k) = f.get(rows[k]);
      out[f.name] = a;
    }
  }
  return out;
}

py::dict nu_c_dict(const NuCEstimate& e) {
  py::dict d;
  d["found"] = e.found;
  d["nu_c"] = e.found ? py::object(py::float_(e.nu_c)) : py::object(py::none());
  d["uncertainty"] = e.uncertainty;
  d["onset"] = e.z_found ? py::object(py::float_(e.z_nu_c)) : py::object(py::none());
  d["onset_half_width"] = e.z_half_width;
  d["Z_c"] = e.z_c;
  d["fit"] = e.p_found ? py::object(py::float_(e.p_nu_c)) : py::object(py::none());
  d["fit_slope"] = e.p_slope;
  d["summary"] = e.summary;
  return d;
}

// ---- run ----
class PyRun {
 public:
  explicit PyRun(const Settings& s) : experiment_(std::make_unique<Experiment>(s)) {
    for (const std::string& w : experiment_->warnings())
      if (PyErr_WarnEx(PyExc_UserWarning, w.c_str(), 2) != 0) throw py::error_already_set();
  }

  // The next state at rest the sweep records; the sweep advances (GIL released)
  // only as far as that row.
  PyState next() {
    std::lock_guard<std::mutex> lock(busy_);
    run_in_slices([&] {
      if (!ready_.empty() || experiment_->done()) return true;
      const Settings& settings = experiment_->settings();
      experiment_->advance(slice_steps(experiment_->world().state().size()),
                           [&](const Measurement& m, const World& w) { ready_.push_back(capture(w, m, settings)); });
      return !ready_.empty() || experiment_->done();
    });
    if (ready_.empty()) throw py::stop_iteration();
    PyState s = std::move(ready_.front());
    ready_.pop_front();
    return s;
  }

  const Experiment& experiment() const { return *experiment_; }

 private:
  std::unique_ptr<Experiment> experiment_;
  std::deque<PyState> ready_;
  std::mutex busy_;
};

// ---- jam ----
py::tuple jam(const py::object& scene, double tolerance, std::optional<std::pair<double, double>> window,
              std::optional<double> start, std::optional<int> threads) {
  const Settings settings = settings_of(scene);
  JamOptions opt;  // as `granular jam` sets them (app/cli/jam_command.cpp)
  opt.tolerance = tolerance;
  opt.nu_low = window ? window->first : settings.protocol.nu_start;
  opt.nu_high = window ? window->second : settings.protocol.nu_end;
  opt.start_nu = start.value_or(NAN);
  opt.step = settings.protocol.step;
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  opt.threads = threads.value_or(std::min(2, cores));
  if (const auto problems = opt.validate(); !problems.empty()) throw Error(ErrorKind::Scene, problems);

  // The packing: the scene at rest at the window's low end.
  Settings first = settings;
  first.protocol.nu_start = first.protocol.nu_end = opt.nu_low;
  first.protocol.step_unit = StepUnit::PackingFraction;
  std::unique_ptr<Experiment> e;
  {
    py::gil_scoped_release release;
    e = std::make_unique<Experiment>(first);
  }
  run_in_slices([&] {
    e->advance(4096);
    return e->done();
  });
  std::unique_ptr<JammingFinder> finder;
  {
    py::gil_scoped_release release;
    finder = std::make_unique<JammingFinder>(settings, e->stability(), e->world(), opt);
  }
  run_in_slices([&] { return finder->advance(4096); });
  PyState at = capture(finder->jammed_state(), finder->at_jamming(), settings);
  return py::make_tuple(finder->nu_j(), at);
}

// ---- ensemble ----
std::vector<std::uint64_t> seeds_of(const py::object& seeds) {
  std::vector<std::uint64_t> out;
  if (py::isinstance<py::str>(seeds)) {  // "A-B", as --seeds
    const std::string text = seeds.cast<std::string>();
    const std::size_t dash = text.find('-');
    try {
      const std::uint64_t a = std::stoull(text.substr(0, dash));
      const std::uint64_t b = dash == std::string::npos ? a : std::stoull(text.substr(dash + 1));
      for (std::uint64_t k = a; k <= b; ++k) out.push_back(k);
    } catch (const std::exception&) {
      throw Error(ErrorKind::Scene, "seeds='" + text + "': seeds are whole numbers, a range A-B with A <= B (e.g. "
                                    "seeds='1-16' or seeds=range(1, 17))");
    }
  } else {
    for (const py::handle s : seeds) out.push_back(s.cast<std::uint64_t>());
  }
  if (out.empty()) throw Error(ErrorKind::Scene, "seeds: give at least one seed (e.g. seeds=range(1, 17))");
  return out;
}

py::dict members_table(const std::vector<MemberResult>& rs) {
  auto col = [&](auto get) {
    py::array_t<double> a(static_cast<py::ssize_t>(rs.size()));
    auto v = a.mutable_unchecked<1>();
    for (std::size_t k = 0; k < rs.size(); ++k) v(k) = get(rs[k]);
    return a;
  };
  auto icol = [&](auto get) {
    py::array_t<long long> a(static_cast<py::ssize_t>(rs.size()));
    auto v = a.mutable_unchecked<1>();
    for (std::size_t k = 0; k < rs.size(); ++k) v(k) = get(rs[k]);
    return a;
  };
  // seeds.csv's columns (app/cli/ensemble_command.cpp); NaN where that file has an empty cell.
  py::dict d;
  d["seed"] = icol([](const MemberResult& r) { return static_cast<long long>(r.member.seed); });
  d["N"] = icol([](const MemberResult& r) { return r.grains; });
  d["nu_J"] = col([](const MemberResult& r) { return r.nu_j; });
  d["nu_unjammed"] = col([](const MemberResult& r) { return r.nu_unjammed; });
  d["Z_c"] = col([](const MemberResult& r) { return r.z_c; });
  d["isostatic_excess_at_J"] = col([](const MemberResult& r) { return r.excess_at_j; });
  d["P_J"] = col([](const MemberResult& r) { return r.pressure_at_j; });
  d["nu_c_onset"] = col([](const MemberResult& r) { return r.sweep.z_found ? r.sweep.z_nu_c : NAN; });
  d["nu_c_fit"] = col([](const MemberResult& r) { return r.sweep.p_found ? r.sweep.p_nu_c : NAN; });
  d["nu_c"] = col([](const MemberResult& r) { return r.sweep.found ? r.sweep.nu_c : NAN; });
  d["beta"] = col([](const MemberResult& r) { return r.beta.exponent; });
  d["beta_stderr"] = col([](const MemberResult& r) { return r.beta.exponent_stderr; });
  d["psi"] = col([](const MemberResult& r) { return r.psi.exponent; });
  d["psi_stderr"] = col([](const MemberResult& r) { return r.psi.exponent_stderr; });
  d["steps"] = icol([](const MemberResult& r) { return r.steps; });
  d["seconds"] = col([](const MemberResult& r) { return r.seconds; });
  d["beta_iso"] = col([](const MemberResult& r) { return r.beta_iso.exponent; });
  d["beta_iso_stderr"] = col([](const MemberResult& r) { return r.beta_iso.exponent_stderr; });
  return d;
}

py::dict summary_table(const std::vector<EnsembleSummary>& es) {
  auto col = [&](auto get) {
    py::array_t<double> a(static_cast<py::ssize_t>(es.size()));
    auto v = a.mutable_unchecked<1>();
    for (std::size_t k = 0; k < es.size(); ++k) v(k) = get(es[k]);
    return a;
  };
  auto icol = [&](auto get) {
    py::array_t<long long> a(static_cast<py::ssize_t>(es.size()));
    auto v = a.mutable_unchecked<1>();
    for (std::size_t k = 0; k < es.size(); ++k) v(k) = get(es[k]);
    return a;
  };
  // summary.csv's columns.
  py::dict d;
  d["N"] = icol([](const EnsembleSummary& e) { return e.grains; });
  d["seeds"] = icol([](const EnsembleSummary& e) { return e.members; });
  d["nu_J_mean"] = col([](const EnsembleSummary& e) { return e.nu_j_mean; });
  d["nu_J_sd"] = col([](const EnsembleSummary& e) { return e.nu_j_sd; });
  d["nu_c_mean"] = col([](const EnsembleSummary& e) { return e.nu_c_mean; });
  d["nu_c_sd"] = col([](const EnsembleSummary& e) { return e.nu_c_sd; });
  d["nu_c_seeds"] = icol([](const EnsembleSummary& e) { return e.nu_c_members; });
  d["Z_c_mean"] = col([](const EnsembleSummary& e) { return e.z_c_mean; });
  d["Z_c_sd"] = col([](const EnsembleSummary& e) { return e.z_c_sd; });
  d["beta"] = col([](const EnsembleSummary& e) { return e.beta.fit.exponent; });
  d["beta_err"] = col([](const EnsembleSummary& e) { return e.beta.exponent_err; });
  d["beta_points"] = icol([](const EnsembleSummary& e) { return e.beta.fit.points; });
  d["psi"] = col([](const EnsembleSummary& e) { return e.psi.fit.exponent; });
  d["psi_err"] = col([](const EnsembleSummary& e) { return e.psi.exponent_err; });
  d["psi_points"] = icol([](const EnsembleSummary& e) { return e.psi.fit.points; });
  d["beta_iso"] = col([](const EnsembleSummary& e) { return e.beta_iso.fit.exponent; });
  d["beta_iso_err"] = col([](const EnsembleSummary& e) { return e.beta_iso.exponent_err; });
  d["beta_iso_points"] = icol([](const EnsembleSummary& e) { return e.beta_iso.fit.points; });
  // The mechanics (ensemble.hpp): periodic 1, B and G; 0, the wall's stiffnesses.
  d["periodic"] = icol([](const EnsembleSummary& e) { return e.periodic ? 1 : 0; });
  d["G_exponent"] = col([](const EnsembleSummary& e) { return e.shear.fit.exponent; });
  d["G_exponent_err"] = col([](const EnsembleSummary& e) { return e.shear.exponent_err; });
  d["G_points"] = icol([](const EnsembleSummary& e) { return e.shear.fit.points; });
  d["B_mean"] = col([](const EnsembleSummary& e) { return e.bulk_mean; });
  d["B_sd"] = col([](const EnsembleSummary& e) { return e.bulk_sd; });
  d["B_ratio"] = col([](const EnsembleSummary& e) { return e.bulk_ratio; });
  d["B_exponent"] = col([](const EnsembleSummary& e) { return e.compression.fit.exponent; });
  d["B_exponent_err"] = col([](const EnsembleSummary& e) { return e.compression.exponent_err; });
  d["omega_star_exponent"] = col([](const EnsembleSummary& e) { return e.omega_star.fit.exponent; });
  d["omega_star_exponent_err"] = col([](const EnsembleSummary& e) { return e.omega_star.exponent_err; });
  d["omega_star_points"] = icol([](const EnsembleSummary& e) { return e.omega_star.fit.points; });
  d["omega_star_seeds_exponent"] = col([](const EnsembleSummary& e) { return e.omega_star_seeds.fit.exponent; });
  d["omega_star_seeds_exponent_err"] = col([](const EnsembleSummary& e) { return e.omega_star_seeds.exponent_err; });
  d["omega_star_unresolved"] = icol([](const EnsembleSummary& e) { return e.omega_star_unresolved; });
  d["states"] = icol([](const EnsembleSummary& e) { return e.states; });
  d["G_negative"] = icol([](const EnsembleSummary& e) { return e.shear_negative; });
  d["G_simple_negative"] = col([](const EnsembleSummary& e) {  // NaN between walls, as the CSV's empty cell
    return e.periodic ? static_cast<double>(e.shear_simple_negative) : NAN;
  });
  d["G_pure_negative"] = col([](const EnsembleSummary& e) {
    return e.periodic ? static_cast<double>(e.shear_pure_negative) : NAN;
  });
  d["unstable_states"] = icol([](const EnsembleSummary& e) { return e.unstable; });
  d["floppy_states"] = icol([](const EnsembleSummary& e) { return e.floppy; });
  return d;
}

// Members on `jobs` threads of their own; this thread waits with the GIL
// released and, on Ctrl-C or a member's error, stops the others within a slice.
py::dict ensemble(const py::object& scene_arg, const py::object& seeds_arg, std::optional<std::vector<int>> sizes_arg,
                  std::optional<int> jobs_arg, double tolerance) {
  const Settings scene = settings_of(scene_arg);
  const std::vector<std::uint64_t> seeds = seeds_of(seeds_arg);
  EnsembleOptions opt;  // as `granular ensemble` sets them
  opt.tolerance = tolerance;
  if (opt.dnu.front() < opt.tolerance) {  // a coarse finder: the series starts at its tolerance
    std::vector<double> d;
    for (double v : opt.dnu)
      if (v >= opt.tolerance) d.push_back(v);
    if (d.size() < 2) d = {opt.tolerance, 10 * opt.tolerance};
    opt.dnu = d;
  }
  if (const auto problems = opt.validate(); !problems.empty()) throw Error(ErrorKind::Scene, problems);
  const std::vector<int> sizes = sizes_arg ? *sizes_arg : std::vector<int>{scene.grains.count};
  for (std::size_t i = 0; i < sizes.size(); ++i) {
    if (sizes[i] < kMinMemberGrains)
      throw Error(ErrorKind::Scene, fmt::format("sizes: a size of {} grains: an ensemble member needs at least {}; "
                                                "give sizes of {} or more",
                                                sizes[i], kMinMemberGrains, kMinMemberGrains));
    for (std::size_t j = 0; j < i; ++j)
      if (sizes[i] == sizes[j]) throw Error(ErrorKind::Scene, fmt::format("sizes: {} is given twice; give each size once", sizes[i]));
  }
  std::vector<EnsembleMember> members;
  for (int n : sizes)
    for (std::uint64_t s : seeds) {
      members.push_back({s, n});
      (void)member_settings(scene, members.back());  // every size checked before anything runs
    }
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int jobs = std::max(1, std::min<int>(jobs_arg.value_or(cores), static_cast<int>(members.size())));

  std::vector<std::optional<MemberResult>> results(members.size());
  std::atomic<bool> stop{false};
  std::mutex mutex;
  std::condition_variable ended;
  std::size_t next = 0;
  int running = jobs;
  std::exception_ptr failure;
  auto worker = [&] {
    for (;;) {
      std::size_t k = 0;
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (stop.load() || next >= members.size()) break;
        k = next++;
      }
      try {
        results[k] = run_member(scene, members[k], opt, &stop);
      } catch (const MemberInterrupted&) {
        break;
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!failure) failure = std::current_exception();
        stop.store(true);
        break;
      }
    }
    std::lock_guard<std::mutex> lock(mutex);
    --running;
    ended.notify_all();
  };
  std::vector<std::thread> threads;
  for (int k = 0; k < jobs; ++k) threads.emplace_back(worker);
  auto join = [&] {
    py::gil_scoped_release release;
    for (std::thread& t : threads) t.join();
  };
  try {
    run_in_slices([&] {
      std::unique_lock<std::mutex> lock(mutex);
      ended.wait_for(lock, std::chrono::milliseconds(100), [&] { return running == 0; });
      return running == 0;
    });
  } catch (...) {  // KeyboardInterrupt: the members stop within a slice
    stop.store(true);
    join();
    throw;
  }
  join();
  if (failure) std::rethrow_exception(failure);

  std::vector<MemberResult> done;
  for (auto& r : results) done.push_back(std::move(*r));
  std::vector<EnsembleSummary> summaries;
  {
    py::gil_scoped_release release;
    for (int n : sizes) {
      std::vector<MemberResult> same;
      for (const MemberResult& r : done)
        if (r.grains == n) same.push_back(r);
      summaries.push_back(summarise(same));
    }
  }
  py::dict out;
  out["members"] = members_table(done);
  out["summary"] = summary_table(summaries);
  py::list sweeps;
  for (const MemberResult& r : done) sweeps.append(columns(r.rows));
  out["sweeps"] = sweeps;
  return out;
}

}  // namespace

void bind_protocols(py::module_& m) {
  py::class_<PyRun>(m, "Run", "A sweep under way: iterate for its states at rest (run()).")
      .def("__iter__", [](py::object self) { return self; })
      .def("__next__", &PyRun::next)
      .def_property_readonly("done", [](const PyRun& r) { return r.experiment().done(); })
      .def_property_readonly("nu", [](const PyRun& r) { return r.experiment().nu(); }, "Where the walls are now")
      .def_property_readonly("steps", [](const PyRun& r) { return r.experiment().world().steps(); })
      .def_property_readonly("scene", [](const PyRun& r) { return PyScene{r.experiment().settings()}; })
      .def_property_readonly("rows", [](const PyRun& r) { return columns(r.experiment().rows()); },
                             "Every row so far as {CSV column: numpy array}")
      .def("nu_c", [](const PyRun& r) {
        NuCOptions o;
        o.periodic = r.experiment().settings().box.boundary == Boundary::Periodic;
        return nu_c_dict(estimate_nu_c(r.experiment().rows(), o));
      }, "nu_c from the rows so far, as `granular run` prints it at the end ('summary')")
      .def("__repr__", [](const PyRun& r) {
        const Experiment& e = r.experiment();
        return fmt::format("<granular.Run '{}': {} rows, nu = {:.4f}{}>", e.settings().name, e.rows().size(), e.nu(),
                           e.done() ? ", done" : "");
      });
  m.def("run", [](const py::object& scene) { return std::make_unique<PyRun>(settings_of(scene)); }, py::arg("scene"),
        "The scene's compression sweep: an iterator over its states at rest, the rows of `granular run` bit for bit");
  m.def("jam", &jam, py::arg("scene"), py::kw_only(), py::arg("tolerance") = 1e-4, py::arg("window") = py::none(),
        py::arg("start") = py::none(), py::arg("threads") = py::none(),
        "The jamming point of the scene's packing at rest at the window's low end, as `granular jam` finds it: "
        "(nu_J, the State there)");
  m.def("ensemble", &ensemble, py::arg("scene"), py::kw_only(), py::arg("seeds") = "1-16",
        py::arg("sizes") = py::none(), py::arg("jobs") = py::none(), py::arg("tolerance") = 1e-4,
        "Members over seeds (and sizes), each measured from its own nu_J, as `granular ensemble` runs them: "
        "{'members': seeds.csv's columns, 'summary': summary.csv's columns, 'sweeps': each member's rows}");
}

}  // namespace granular::python
