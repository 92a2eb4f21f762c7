// LAMMPS export (lammps_export.hpp): data file, input script, exact masses, and
// the readers of LAMMPS's dumps and logs.
//
// The input script is written for LAMMPS 29Sep2021 (Debian 12), whose quirks
// shape it:
//  - the relaxation is `run max_relax_steps` with fix halt checking every step;
//    the thermo keyword `elapsed` may be used only during a run, so the check
//    after the run uses the kinetic energy alone (the compute is current: fix halt
//    invoked it on the last step);
//  - every `run` starts with a setup that recomputes the forces with the full-step
//    velocity. The engine does the same after each wall move (refresh_after_move),
//    so the runs are cut exactly where the engine moves the walls, and the one
//    extra `run 0` (to make the contact count current for the record) sits where
//    a move follows anyway;
//  - a formula reads another equal-style variable as "%.15g" text (Variable::
//    retrieve), so every number the protocol computes with is an internal-style
//    variable (read as a double) or inline, and `$(expr:%.17g)` keeps every digit
//    where a number is substituted (set, change_box): the walls land on the
//    engine's grid heights bit for bit. Equal-style variables serve thermo output
//    and messages only;
//  - a data-file density becomes mass through 4/3 pi r^3 (see lammps_exact_density);
//  - user text (the scene's name, the command line) appears only inside comments
//    and the data file's title, escaped by lammps_comment_text so that it cannot
//    end the comment, continue it onto the next command, or start a command.
#include "granular/lammps_export.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "granular/atomic_file.hpp"
#include "granular/error.hpp"
#include "granular/scene_builder.hpp"
#include "user_text.hpp"

namespace granular {
namespace {

// The shortest %g text that reads back to the same double (LAMMPS parses with strtod).
std::string g17(double v) {
  std::string text;
  for (int digits = 15; digits <= 17; ++digits) {
    text = fmt::format("{:.{}g}", v, digits);
    if (std::strtod(text.c_str(), nullptr) == v) break;
  }
  return text;
}

// User text as it may stand in a `#` comment or the data file's title line. LAMMPS
// (Input::file) reads a line up to a newline as a C string (a NUL drops the rest of
// the line and joins the next one to it), goes on to the next line when the last
// printable character is '&' or the line holds an odd number of """, and only then
// strips the comment. So control characters become \xNN, a third '"' in a row and
// a final '&' too: the text stays on its line and the next command stays one.
std::string lammps_comment_text(std::string_view text) {
  const std::string escaped = escape_control_characters(text);
  std::string out;
  int quotes = 0;  // '"' just written in a row
  for (const char c : escaped) {
    quotes = c == '"' ? quotes + 1 : 0;
    if (quotes == 3) {
      out += "\\x22";
      quotes = 0;
    } else {
      out += c;
    }
  }
  const std::size_t last = out.find_last_not_of(' ');
  if (last != std::string::npos && out[last] == '&') out.replace(last, 1, "\\x26");
  return out;
}

// LAMMPS's MY_PI, as math_const.h spells it.
constexpr double kLammpsPi = 3.14159265358979323846;

int lammps_type(GrainKind k) {
  switch (k) {
    case GrainKind::Free: return 1;
    case GrainKind::Bottom: return 2;
    case GrainKind::Top: return 3;
  }
  return 1;
}

std::string data_file(const Settings& settings, const State& s, const Box& box, LammpsExport& e,
                      std::string& masses) {
  std::ostringstream out;
  out << "granular scene '" << lammps_comment_text(settings.name) << "': " << s.n_free << " free grains, " << s.size() - s.n_free
      << " wall particles (atom_style sphere, 2D; types 1 free, 2 bottom wall, 3 top wall)\n\n";
  out << s.size() << " atoms\n3 atom types\n\n";
  out << "0 " << g17(box.width) << " xlo xhi\n";
  if (box.periodic_y) {
    out << "0 " << g17(box.height) << " ylo yhi\n";
  } else {
    // Fixed in y: room for the wall rows and a margin; the top row only comes down.
    const double margin = box.wall_radius + 1.0;
    out << g17(box.y_bottom - margin) << " " << g17(box.y_top + margin) << " ylo yhi\n";
  }
  out << "-0.5 0.5 zlo zhi\n\n";
  // atom-ID atom-type diameter density x y z. LAMMPS: mass = density * 4/3 pi r^3.
  out << "Atoms # sphere\n\n";
  std::ostringstream mass_rows;
  int mass_file_atoms = 0;
  for (int i = 0; i < s.size(); ++i) {
    const double r = s.radius[i], m = s.mass[i];
    const std::optional<double> exact = lammps_exact_density(r, m);
    double density = 0;
    if (exact) {
      density = *exact;
      ++e.exact_density_atoms;
    } else {
      const double rr = 0.5 * (2.0 * r);
      density = m / (4.0 * kLammpsPi / 3.0 * rr * rr * rr);
      mass_rows << i + 1 << " " << g17(m) << "\n";
      ++mass_file_atoms;
    }
    out << i + 1 << " " << lammps_type(s.kind[i]) << " " << g17(2.0 * r) << " " << g17(density) << " " << g17(s.x[i])
        << " " << g17(s.y[i]) << " 0\n";
  }
  out << "\nVelocities\n\n";
  for (int i = 0; i < s.size(); ++i) {
    const bool free = s.kind[i] == GrainKind::Free;
    out << i + 1 << " " << g17(free ? s.vx[i] : 0.0) << " " << g17(free ? s.vy[i] : 0.0) << " 0 0 0 0\n";
  }
  if (mass_file_atoms > 0) {
    masses = "# granular: exact masses (LAMMPS atomfile: a count, then atom-ID mass) of the atoms for which\n"
             "# no density d gives d * 4/3 pi r^3 == mass in double precision; in.granular sets them.\n" +
             std::to_string(mass_file_atoms) + "\n" + mass_rows.str();
  }
  return out.str();
}

std::string header(const Settings& settings, const State& s, const LammpsExportOptions& o, const LammpsExport& e,
                   bool periodic) {
  std::ostringstream h;
  h << "# in.granular: LAMMPS input for the granular scene '" << lammps_comment_text(settings.name) << "' ("
    << s.n_free << " free grains, " << s.size() - s.n_free << " wall particles).\n";
  if (!o.command_line.empty()) h << "# Written by: " << lammps_comment_text(o.command_line) << "\n";
  h << "#\n"
       "# Run it from this folder (the script loops with `jump SELF`, so give it as a file, not on stdin):\n"
       "#   lmp -in in.granular                      # serial\n"
       "#   mpirun -np K lmp -in in.granular         # K MPI ranks, spatial domain decomposition\n"
       "# The MPI run is the way to run scenes too large for one machine: give mpirun a hostfile\n"
       "# (mpirun -np K --hostfile HOSTS lmp -in in.granular): rank 0 reads these files and hands each\n"
       "# rank the atoms of its part of the box, so no node holds more than its share in memory.\n"
       "# As root, Open MPI also wants --allow-run-as-root.\n"
       "# Needs LAMMPS with the GRANULAR package (Debian 12: apt-get install lammps openmpi-bin, which\n"
       "# is LAMMPS 29Sep2021; `lmp -h` lists gran/hooke and granular). Writes log.lammps and\n";
  if (o.run_steps > 0)
    h << "# (with dump_every) dump.granular.\n";
  else
    h << "# relaxed.granular.csv, one row per relaxed state.\n";
  h << "#\n"
       "# The model (granular's physics.md) in LAMMPS's words:\n"
       "#   F_ij = [k_n delta - gamma_n m_ij v_n] n,  delta = R_i + R_j - r_ij > 0,  m_ij = m_i m_j/(m_i + m_j).\n";
  const bool clamp = e.clamped;
  if (e.pair_style == "gran/hooke")
    h << "#   pair_style gran/hooke k_n 0 gamma_n 0 0 0: Kt = 0, gamma_t = 0, no friction (xmu = 0), dampflag 0.\n"
         "#   Its meff is m_ij and its gamma_n is our gamma_n (F = kn delta - meff gamman vn, not halved).\n";
  else
    h << "#   pair_style granular, hooke k_n gamma_n with damping mass_velocity (eta_n = gamma_n m_eff) and\n"
         "#   tangential linear_nohistory 0 0: the same law as gran/hooke k_n 0 gamma_n 0 0 0.\n";
  if (clamp)
    h << "#   limit_damping: the force is clamped at zero, never attractive (contact.non_attractive = true).\n";
  else
    h << "#   No limit_damping: the dashpot may pull at the end of a contact, as our contact.non_attractive =\n"
         "#   false does. (LAMMPS 29Sep2021 clamps only with limit_damping; older sources always clamp.)\n";
  h << "#   fix nve gives the dashpot the half-step velocity v(t + dt/2): our time.damping_velocity =\n"
       "#   \"half-step\". Without rotation or tangential force fix nve (not nve/sphere) is the whole story.\n"
       "#   2D: dimension 2, z = 0, fix enforce2d.\n";
  if (!periodic)
    h << "#   Types: 1 free grains, 2 bottom wall, 3 top wall. The walls are not integrated (not in fix nve)\n"
         "#   and do not interact with each other (neigh_modify exclude). There is deliberately no fix freeze:\n"
         "#   gran/hooke would then use the grain's own mass as meff, where ours uses the wall particle's mass.\n";
  h << "#   Masses: LAMMPS turns a data-file density into mass as 4/3 pi r^3 density, also in 2D. The\n"
       "#   densities are chosen so that this gives our (disk) mass bit for bit; where no double does (" +
           std::to_string(e.atoms - e.exact_density_atoms) +
           " of\n"
           "#   " + std::to_string(e.atoms) +
           " atoms here) the exact mass comes from mass.granular.\n"
       "#   Neighbour skin: the engine's (it changes no result, only when lists are rebuilt).\n";
  if (o.run_steps == 0) {
    h << "#\n"
         "# The protocol (physics.md, Protocol), as `granular run` does it: relax until the mean kinetic\n"
         "# energy per free grain is at or below the threshold (fix halt, checked every step, never before\n"
         "# min_relax steps), record the state, compress to the next nu on the grid, repeat to nu_end.\n";
    if (settings.protocol.step_unit == StepUnit::PackingFraction)
      h << "# The grid is met exactly: nu_k = nu_start + k step, "
        << (periodic ? "both periods scaled by sqrt(nu / nu_k) (change_box remap).\n"
                     : "walls at H_k = A_free / (W nu_k) (set the top row's y).\n")
        << "# The approach from the placement to nu_start (k < 0) is affine and unrelaxed, min_relax steps\n"
           "# per grid step, and records nothing. The trajectory is the engine's up to round-off, which a\n"
           "# long, chaotic run amplifies: expect the same relaxed states statistically, not bit for bit.\n";
    else
      h << "# Each compression moves the top wall down by protocol.step; every relaxed state with\n"
           "# nu >= nu_start is recorded.\n";
  }
  return h.str();
}

// An internal-style variable set to an expression's value with every digit. LAMMPS
// hands an equal-style variable to another formula as "%.15g" text (retrieve()),
// while internal-style ones are read as doubles; and `variable X internal` keeps an
// existing X, so it is deleted first.
std::string set_internal(const std::string& name, const std::string& expr, const std::string& comment = "") {
  std::string out = "variable        " + name + " delete\n" + "variable        " + name + " internal $(" + expr +
                    ":%.17g)";
  if (!comment.empty()) out += "   # " + comment;
  return out + "\n";
}

std::string internal_constant(const std::string& name, const std::string& value, const std::string& comment = "") {
  std::string out = "variable        " + name + " internal " + value;
  if (!comment.empty()) out += "   # " + comment;
  return out + "\n";
}

// Compression of a walled box to the top-wall height in variable y_top_k: the
// free grains rescaled about the bottom row with the top row (affine, as
// World::scale_affine), or the top row alone (jump, World::move_top_wall).
// `affine_if`: a LAMMPS condition for affine in jump mode ("" = never).
void walls_move(std::ostream& in, const Settings& settings, const std::string& affine_if) {
  in << set_internal("sy", "(v_y_top_k-v_y_bottom)/(bound(top,ymax)-v_y_bottom)");
  if (settings.protocol.mode == CompressionMode::Affine) {
    in << "set             group free y v_y_affine\n";
  } else if (!affine_if.empty()) {
    in << "if              \"" << affine_if << "\" then \"set group free y v_y_affine\"\n";
  }
  in << "set             group top y $(v_y_top_k:%.17g)\n";
}

// ---- the input script's sections, in script order ----

void particles(std::ostream& in, bool periodic, bool has_masses) {
  in << "\n# ---- the particles ----\n"
        "units           lj\n"
        "atom_style      sphere\n"
        "dimension       2\n"
     << "boundary        p " << (periodic ? "p" : "f") << " p\n"
     << "atom_modify     map yes\n"
        "comm_modify     vel yes\n"
        "newton          on\n"
        "read_data       data.granular\n";
  if (has_masses)
    in << "variable        exact_mass atomfile mass.granular\n"
          "variable        has_exact_mass atom v_exact_mass>0\n"
          "group           exact_mass variable has_exact_mass\n"
          "set             group exact_mass mass v_exact_mass\n";
  in << "group           free type 1\n";
  if (!periodic) in << "group           bottom type 2\ngroup           top type 3\n";
}

void contact_law(std::ostream& in, const WorldSettings& world, const LammpsExport& e, bool periodic) {
  in << "\n# ---- the contact law and the integrator ----\n";
  const ContactLaw& law = world.law;
  if (e.pair_style == "gran/hooke") {
    in << "pair_style      gran/hooke " << g17(law.k_n) << " 0 " << g17(law.gamma_n) << " 0 0 0"
       << (law.non_attractive ? " limit_damping" : "") << "\n"
       << "pair_coeff      * *\n";
  } else {
    in << "pair_style      granular\n"
       << "pair_coeff      * * hooke " << g17(law.k_n) << " " << g17(law.gamma_n)
       << " damping mass_velocity tangential linear_nohistory 0 0" << (law.non_attractive ? " limit_damping" : "")
       << "\n";
  }
  in << "neighbor        " << g17(world.skin) << " bin\n"
     << "neigh_modify    delay 0 every 1 check yes";
  if (!periodic) in << " exclude type 2 2 exclude type 3 3 exclude type 2 3";
  in << "\n"
        "fix             integrate free nve\n"
        "fix             plane all enforce2d\n"
     << "timestep        " << g17(world.dt) << "\n";
}

// The expressions that the measurement defines and the protocol computes and records with.
struct Measures {
  std::string height;            // the packing height (Box::packing_height)
  std::string nu;                // the packing fraction
  std::string pressure_columns;  // relaxed.granular.csv's pressure columns
  std::string pressure_values;   // and their values, with every digit
};

// The mean kinetic energy per free grain, and the target nu_k of grid step k
// (Experiment::nu_of_grid).
const char* const kKeMean = "c_ke_free/v_n_free";
const char* const kNuK = "(v_nu_start+v_k*v_nu_step)";

Measures measures(std::ostream& in, const State& s, const Box& box, const LammpsExportOptions& o, bool periodic) {
  // Numbers the protocol computes with are internal-style (full double precision,
  // see set_internal); equal-style ones are for thermo output and messages.
  const double free_area = std::acos(-1.0) * s.radius.head(s.n_free).square().sum();
  Measures m;
  m.height = periodic ? "ly" : "(bound(top,ymax)-v_y_bottom-2*v_wall_radius)";
  m.nu = "v_free_area/(lx*" + m.height + ")";
  in << "\n# ---- what is measured (physics.md) ----\n"
     << internal_constant("free_area", g17(free_area), "pi sum R^2 of the free grains")
     << internal_constant("n_free", std::to_string(s.n_free));
  if (!periodic)
    in << internal_constant("wall_radius", g17(box.wall_radius))
       << internal_constant("y_bottom", g17(box.y_bottom), "centre line of the bottom row; the top row's is bound(top,ymax)");
  in << "compute         ke_free free ke\n"
        "variable        ke_mean equal c_ke_free/v_n_free   # mean kinetic energy per free grain\n"
     << "variable        height equal " << m.height
     << (periodic ? "\n" : "   # between the rows' centre lines, less one wall diameter\n")
     << "variable        nu equal " << m.nu << "\n"
     << "compute         contacts all contact/atom\n"
        "compute         contact_sum free reduce sum c_contacts\n"
        "variable        Z equal c_contact_sum/v_n_free   # free-wall contacts once, free-free twice\n";
  std::string pressure_thermo;
  if (periodic) {
    in << "compute         virial all pressure NULL virial\n"
          "variable        P_virial equal c_virial   # (sigma_xx + sigma_yy) / 2 of the contacts\n";
    m.pressure_columns = "P_virial";
    m.pressure_values = "$(c_virial:%.17g)";
    pressure_thermo = " v_P_virial";
  } else {
    in << "variable        P_top equal fcm(top,y)/lx   # wall force per unit length\n"
          "variable        P_bottom equal -fcm(bottom,y)/lx\n";
    m.pressure_columns = "P_top,P_bottom";
    m.pressure_values = "$(fcm(top,y)/lx:%.17g),$(-fcm(bottom,y)/lx:%.17g)";
    pressure_thermo = " v_P_top v_P_bottom";
  }
  in << "thermo_style    custom step time v_nu v_ke_mean v_Z" << pressure_thermo << "\n"
     << "thermo_modify   norm no\n"
     << "thermo          " << std::max<long long>(0, o.thermo_every) << "\n";
  return m;
}

void plain_run(std::ostream& in, const LammpsExportOptions& o) {
  in << "\n# ---- a plain run from the state: no protocol moves ----\n";
  if (o.dump_every > 0)
    in << "dump            positions all custom " << o.dump_every << " dump.granular id type x y vx vy\n"
       << "dump_modify     positions format float %.17g sort id\n";
  in << "run             " << o.run_steps << "\n";
}

// The protocol's constants, the CSV's header row, the grid index, the relaxation's
// halt and the compression's variables.
void protocol_setup(std::ostream& in, const ProtocolSettings& p, const State& s, long long min_relax_steps,
                    const Measures& m, bool periodic) {
  const bool grid = p.step_unit == StepUnit::PackingFraction;
  in << "\n# ---- the protocol ----\n"
     << internal_constant("nu_start", g17(p.nu_start)) << internal_constant("nu_end", g17(p.nu_end))
     << internal_constant("nu_step", g17(p.step), grid ? "in nu" : "a wall displacement")
     << internal_constant("threshold", g17(p.relaxation_threshold), "of the mean kinetic energy per free grain")
     << internal_constant("min_relax", std::to_string(min_relax_steps),
                          "steps: the slowest pair's collision time; never relaxed sooner")
     << internal_constant("max_relax", std::to_string(p.max_relax_steps))
     << "variable        row equal 0\n"
     << "print           \"index,grid_index,step,time,nu,height,E_k,ke_mean,Z," << m.pressure_columns
     << "\" file relaxed.granular.csv screen no\n";
  if (grid) {
    in << "variable        k equal $(floor((" << m.nu << "-v_nu_start)/v_nu_step))   # grid index; k < 0: the approach\n"
       << "variable        relaxed equal \"elapsed >= v_min_relax && (v_k < 0 || " << kKeMean
       << " <= v_threshold)\"\n";
  } else {
    in << "variable        k equal -1\n"
       << internal_constant("r_max", g17(s.radius.head(s.n_free).maxCoeff()), "largest free grain")
       << "variable        relaxed equal \"elapsed >= v_min_relax && " << kKeMean << " <= v_threshold\"\n";
  }
  in << "fix             relax free halt 1 v_relaxed == 1 error continue message no\n";
  if (!periodic)
    in << internal_constant("sy", "1") << internal_constant("y_top_k", "0")
       << "variable        y_affine atom v_y_bottom+(y-v_y_bottom)*v_sy   # World::scale_affine\n";
  else
    in << internal_constant("s", "1");
}

// The loop's head: the compression to the next grid point, or one wall step down
// (jumped over on the first pass, which relaxes the placement as it is).
void protocol_compression(std::ostream& in, const Settings& settings, const Measures& m, bool periodic) {
  if (settings.protocol.step_unit == StepUnit::PackingFraction) {
    in << "\nlabel           grid_step\n"
          "variable        k equal ${k}+1\n";
    if (periodic) {
      in << set_internal("s", "sqrt(" + m.nu + "/" + kNuK + ")", "isotropic: both periods shrink by s")
         << "change_box      all x final 0 $(lx*v_s:%.17g) y final 0 $(ly*v_s:%.17g) remap units box\n";
    } else {
      in << set_internal("y_top_k", std::string("v_y_bottom+v_free_area/(lx*") + kNuK + ")+2*v_wall_radius",
                         "H_k = A_free / (W nu_k)");
      // The approach (k <= 0 after the increment) is always affine.
      walls_move(in, settings, "${k} <= 0");
    }
  } else {
    in << "jump            SELF relax\n"
          "\nlabel           compress\n"
       << set_internal("y_top_k", "v_y_bottom+(" + m.height + "-v_nu_step)+2*v_wall_radius", "one step down");
    walls_move(in, settings, "");
    in << "label           relax\n";
  }
}

// The relaxation (an error when it does not reach the threshold in max_relax
// steps, from the first grid point on) and the record of a relaxed state.
void protocol_relax_and_record(std::ostream& in, const Measures& m, bool grid) {
  in << "balance         1.05 shift xy 10 1.05\n"
        "run             ${max_relax}\n"
        "if              \""
     << (grid ? "${k} >= 0 && " : "") << "$(" << kKeMean
     << " > v_threshold)\" then &\n"
        "                \"print 'granular: error: the relaxation did not reach threshold = ${threshold} within "
        "max_relax = ${max_relax} steps at nu = $(v_nu:%.6f); raise max_relax or the threshold'\" &\n"
        "                \"quit 6\"\n";
  // Record: `run 0` makes the contact count current (the next run's setup does the
  // same force pass after the compression anyway).
  const std::string record_if = grid ? "${k} >= 0" : "$(" + m.nu + " >= v_nu_start-1e-12)";
  in << "if              \"" << record_if << "\" then \"jump SELF record\"\n"
     << "jump            SELF next\n"
        "label           record\n"
        "run             0 post no\n"
        "variable        row equal ${row}+1\n"
        "print           \"granular: relaxed state ${row}: nu = $(v_nu:%.6f), step $(step), E_k/N = $(v_ke_mean:%.3e), "
        "Z = $(v_Z:%.4f)\"\n"
        "print           \"$(v_row-1),${k},$(step),$(time:%.17g),$("
     << m.nu << ":%.17g),$(" << m.height << ":%.17g),$(c_ke_free:%.17g),$(" << kKeMean
     << ":%.17g),$(c_contact_sum/v_n_free:%.17g)," << m.pressure_values << "\" append relaxed.granular.csv screen no\n";
}

// The loop's tail: on to the next compression, or done.
void protocol_next(std::ostream& in, const Measures& m, bool grid) {
  in << "label           next\n";
  if (grid) {
    // Experiment::at_end: stop when the next grid point would lie beyond nu_end.
    in << "if              \"$((v_nu_start+(v_k+1)*v_nu_step) > v_nu_end+1e-6*v_nu_step)\" then \"jump SELF done\"\n"
       << "jump            SELF grid_step\n";
  } else {
    in << "if              \"$(" << m.nu << " >= v_nu_end)\" then \"jump SELF done\"\n"
       << "if              \"$(" << m.height << "-v_nu_step <= 2*v_r_max)\" then \"jump SELF done\"\n"
       << "jump            SELF compress\n";
  }
  in << "\nlabel           done\n"
        "print           \"granular: protocol done at nu = $(v_nu:%.6f) after $(step) steps, ${row} relaxed states in "
        "relaxed.granular.csv\"\n";
}

std::string input_script(const Settings& settings, const State& s, const Box& box, const WorldSettings& world,
                         const LammpsExportOptions& o, const LammpsExport& e, bool has_masses,
                         long long min_relax_steps) {
  const bool periodic = box.periodic_y;
  std::ostringstream in;
  in << header(settings, s, o, e, periodic);
  particles(in, periodic, has_masses);
  contact_law(in, world, e, periodic);
  const Measures m = measures(in, s, box, o, periodic);
  if (o.run_steps > 0) {
    plain_run(in, o);
    return in.str();
  }
  const bool grid = settings.protocol.step_unit == StepUnit::PackingFraction;
  protocol_setup(in, settings.protocol, s, min_relax_steps, m, periodic);
  protocol_compression(in, settings, m, periodic);
  protocol_relax_and_record(in, m, grid);
  protocol_next(in, m, grid);
  return in.str();
}

}  // namespace

double lammps_sphere_mass(double diameter, double density) {
  const double r = 0.5 * diameter;
  double m = density;
  m *= 4.0 * kLammpsPi / 3.0 * r * r * r;  // atom_vec_sphere.cpp, data_atom_post
  return m;
}

std::optional<double> lammps_exact_density(double radius, double mass) {
  const double d = 2.0 * radius;
  const double r = 0.5 * d;
  const double guess = mass / (4.0 * kLammpsPi / 3.0 * r * r * r);
  // fl(density * V) is monotone in density: look a few ulps either side.
  double lo = guess, hi = guess;
  if (lammps_sphere_mass(d, guess) == mass) return guess;
  for (int k = 0; k < 8; ++k) {
    lo = std::nextafter(lo, 0.0);
    hi = std::nextafter(hi, INFINITY);
    if (lammps_sphere_mass(d, lo) == mass) return lo;
    if (lammps_sphere_mass(d, hi) == mass) return hi;
  }
  return std::nullopt;
}

LammpsExport export_lammps(const Settings& settings, const LammpsExportOptions& options) {
  InitialScene scene = build_scene(settings);
  LammpsExport e = export_lammps(settings, scene.state, scene.box, scene.world, options);
  return e;
}

LammpsExport export_lammps(const Settings& settings, const State& state, const Box& box, const WorldSettings& world,
                           const LammpsExportOptions& options) {
  LammpsExport e;
  e.atoms = state.size();
  e.pair_style = options.pair == LammpsPairStyle::GranHooke ? "gran/hooke" : "granular";
  e.clamped = world.law.non_attractive;
  if (world.damping != DampingVelocity::HalfStep)
    e.warnings.push_back(std::string("time.damping_velocity = \"") + to_string(world.damping) +
                         "\": LAMMPS's fix nve gives the dashpot the half-step velocity; the exported run uses "
                         "that (--set time.damping_velocity=half-step runs the same in the engine).");
  if (settings.protocol.relaxation == Relaxation::Fire && options.run_steps == 0)
    e.warnings.push_back("protocol.relaxation = \"fire\": the exported protocol relaxes with the dashpots "
                         "(molecular dynamics), as protocol.relaxation = \"dashpot\" does.");
  if (settings.protocol.max_relax_steps > 2147483647LL && options.run_steps == 0)
    e.warnings.push_back("protocol.max_relax_steps is above LAMMPS's 32-bit run length; LAMMPS will refuse it.");

  // min_relax: ceil(t_col of the heaviest pair / dt), as Experiment does.
  double m_ij_min = 0, m_ij_max = 0;
  reduced_mass_range(state, m_ij_min, m_ij_max);
  const double t_col_heaviest = collision_time(world.law.k_n, world.law.gamma_n, m_ij_max);
  const long long min_relax = std::max<long long>(1, std::llround(std::ceil(t_col_heaviest / world.dt)));

  e.data = data_file(settings, state, box, e, e.masses);
  e.input = input_script(settings, state, box, world, options, e, !e.masses.empty(), min_relax);
  return e;
}

void write_lammps_export(const std::string& dir, const LammpsExport& e) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw Error(ErrorKind::Output, "cannot create the folder '" + dir + "'" + (ec ? ": " + ec.message() : "") +
                                       "; choose a writable DIR.");
  // Each file whole or absent (atomic_file.hpp): a full disk or Ctrl-C leaves an
  // earlier export's file as it was, never a truncated one under its name.
  auto write = [&dir](const std::string& name, const std::string& text) {
    write_file_atomically((fs::path(dir) / name).string(), text, "choose a writable DIR or free some disk space");
  };
  write("data.granular", e.data);
  write("in.granular", e.input);
  const fs::path masses = fs::path(dir) / "mass.granular";
  if (!e.masses.empty()) {
    write("mass.granular", e.masses);
  } else {
    fs::remove(masses, ec);  // a stale one from an earlier export would not be read, but would mislead
  }
}

std::vector<LammpsDumpFrame> read_lammps_dump(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw Error(ErrorKind::Input, "cannot read the LAMMPS dump '" + path + "': " + std::strerror(errno));
  std::vector<LammpsDumpFrame> frames;
  std::string line;
  long long line_no = 0;
  auto fail = [&](const std::string& what) {
    throw Error(ErrorKind::Input, path + ":" + std::to_string(line_no) + ": " + what);
  };
  auto next = [&](std::string& out) {
    if (!std::getline(f, out)) return false;
    ++line_no;
    return true;
  };
  while (next(line)) {
    if (line.rfind("ITEM: TIMESTEP", 0) != 0) fail("expected 'ITEM: TIMESTEP', read '" + line + "'");
    LammpsDumpFrame fr;
    if (!next(line)) fail("truncated after ITEM: TIMESTEP");
    fr.step = std::atoll(line.c_str());
    if (!next(line) || line.rfind("ITEM: NUMBER OF ATOMS", 0) != 0) fail("expected 'ITEM: NUMBER OF ATOMS'");
    if (!next(line)) fail("truncated after ITEM: NUMBER OF ATOMS");
    const long long n = std::atoll(line.c_str());
    if (!next(line) || line.rfind("ITEM: BOX BOUNDS", 0) != 0) fail("expected 'ITEM: BOX BOUNDS'");
    for (int d = 0; d < 3; ++d) {
      if (!next(line)) fail("truncated box bounds");
      if (d < 2) {
        std::istringstream b(line);
        b >> fr.box_lo[d] >> fr.box_hi[d];
      }
    }
    if (!next(line) || line.rfind("ITEM: ATOMS", 0) != 0) fail("expected 'ITEM: ATOMS'");
    std::istringstream cols(line.substr(11));
    std::vector<std::string> names;
    for (std::string c; cols >> c;) names.push_back(c);
    auto col = [&](const char* name) {
      const auto it = std::find(names.begin(), names.end(), name);
      if (it == names.end()) fail(std::string("the dump has no column '") + name + "'");
      return static_cast<int>(it - names.begin());
    };
    const int c_id = col("id"), c_type = col("type"), c_x = col("x"), c_y = col("y"), c_vx = col("vx"),
              c_vy = col("vy");
    std::vector<double> v(names.size());
    for (long long a = 0; a < n; ++a) {
      if (!next(line)) fail("truncated: " + std::to_string(n) + " atoms announced, " + std::to_string(a) + " read");
      std::istringstream row(line);
      for (std::size_t k = 0; k < names.size(); ++k)
        if (!(row >> v[k])) fail("unreadable value in column '" + names[k] + "'");
      fr.id.push_back(static_cast<long long>(v[c_id]));
      fr.type.push_back(static_cast<int>(v[c_type]));
      fr.x.push_back(v[c_x]);
      fr.y.push_back(v[c_y]);
      fr.vx.push_back(v[c_vx]);
      fr.vy.push_back(v[c_vy]);
    }
    frames.push_back(std::move(fr));
  }
  return frames;
}

std::vector<LammpsLoopTime> read_lammps_loop_times(const std::string& log_text) {
  std::vector<LammpsLoopTime> out;
  std::istringstream in(log_text);
  std::string line;
  while (std::getline(in, line)) {
    LammpsLoopTime t;
    if (std::sscanf(line.c_str(), "Loop time of %lf on %d procs for %lld steps with %lld atoms", &t.seconds, &t.procs,
                    &t.steps, &t.atoms) == 4)
      out.push_back(t);
  }
  return out;
}

}  // namespace granular
