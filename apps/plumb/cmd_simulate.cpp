// plumb simulate stand|check|stationary|survey|sensor [--sensor FILE.json]
//                [--seed N] [--ideal] [-o OUT]
// A virtual inclinometer (plumb/sim/sensor.hpp, plumb/sim/simulate.hpp) writes the
// files the rest of plumb reads (docs/simulator.md, docs/formats.md).
#include <fmt/format.h>

#include <climits>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <plumb/core/error.hpp>
#include <plumb/io/csv.hpp>
#include <plumb/sim/sensor.hpp>
#include <plumb/sim/simulate.hpp>

#include "cli_options.hpp"
#include "commands.hpp"
#include "io/input_file.hpp"
#include "io/output_file.hpp"

namespace plumb::cli {

namespace {

struct CommonOptions {
  std::string sensor_file;  // empty: the default sensor
  std::uint64_t seed = 1;
  bool ideal = false;
  std::string output = "-";
};

SensorModel load_sensor(const CommonOptions& c) {
  SensorModel s = default_sensor();
  if (!c.sensor_file.empty()) s = sensor_from_json(read_whole(c.sensor_file), c.sensor_file);
  return c.ideal ? without_errors(s) : s;
}

void add_common(CLI::App* cmd, CommonOptions& c, const char* output_help) {
  input_file(cmd->add_option("--sensor", c.sensor_file,
                             "sensor file (JSON, docs/simulator.md); default: the built-in sensor"));
  cmd->add_option("--seed", c.seed, "random seed; the same seed gives the same bytes")
      ->check(whole_number())
      ->capture_default_str();
  cmd->add_flag("--ideal", c.ideal, "switch every sensor error and noise off (site and sample period kept)");
  output_file(cmd->add_option("-o,--output", c.output, output_help))->capture_default_str();
}

void write_vec(csv::RowWriter& w, const Vec3<double>& v) {
  w.number(v.x);
  w.number(v.y);
  w.number(v.z);
}

// A row's gx..bz, then its set_inc, set_tf, set_azi.
template <class Reading, class Set>
void write_reading_and_set(csv::RowWriter& w, const Reading& reading, const Set& set) {
  write_vec(w, reading.g);
  write_vec(w, reading.b);
  w.number(set.inc_deg);
  w.number(set.tf_deg);
  w.number(set.azi_deg);
}

void provenance(csv::RowWriter& w, const char* what, const CommonOptions& c, const SensorModel& s) {
  w.comment(fmt::format("plumb simulate {} --seed {}{}", what, c.seed, c.ideal ? " --ideal" : ""));
  w.comment(fmt::format("sensor: {}", s.name));
  w.comment(fmt::format("site: gravity {} m/s^2, field {} nT, dip {} deg; sample period {} s", s.site.gravity_mps2,
                        s.site.field_nT, s.site.dip_deg, s.sample_period_s));
  w.comment("units: gx,gy,gz m/s^2; bx,by,bz nT; t s; angles deg");
}

// One simulation to a CSV: the sensor loaded (the sensor file, when given,
// is the one input, named if memory runs out), `simulate(sensor)` run, then
// the output opened, the provenance comments and what `write(w, rows)`
// writes, committed.
template <class Simulate, class Write>
void simulate_to_csv(const CommonOptions& c, OutputScope& outputs, const char* what, Simulate simulate, Write write) {
  naming_input_on_bad_alloc(c.sensor_file, [&] {
    const SensorModel s = load_sensor(c);
    const auto rows = simulate(s);
    AtomicOutput out(c.output, outputs);
    csv::RowWriter w(out.stream());
    provenance(w, what, c, s);
    write(w, rows);
    w.flush();
    out.commit();
  });
}

// With `clean`, the rows' clean readings in gx_clean..bz_clean after the
// columns every reader knows.
void write_stand_rows(csv::RowWriter& w, const std::vector<StandRow>& rows, bool clean = false) {
  w.line(clean ? "station,tilt,roll,t,gx,gy,gz,bx,by,bz,set_inc,set_tf,set_azi,gx_clean,gy_clean,gz_clean,bx_clean,"
                 "by_clean,bz_clean"
               : "station,tilt,roll,t,gx,gy,gz,bx,by,bz,set_inc,set_tf,set_azi");
  for (const StandRow& r : rows) {
    w.text(r.station);
    w.integer(r.tilt);
    w.integer(r.roll);
    w.number(r.t_s);
    write_reading_and_set(w, r.reading, r.set);
    if (clean) {
      if (!r.clean) throw DataError("-", 0, "internal: a check row without its clean reading");
      write_vec(w, r.clean->g);
      write_vec(w, r.clean->b);
    }
    w.end_row();
  }
}

std::string list_text(const std::vector<double>& v) {
  std::string s;
  for (double x : v) s += (s.empty() ? "" : ",") + csv::format_number(x);
  return s;
}

// ------------------------------------------------------------------ stand --
void add_stand(CLI::App* sim, OutputScope& outputs) {
  struct Opts {
    CommonOptions c;
    StandPlan plan;
  };
  auto o = std::make_shared<Opts>();
  auto* cmd = sim->add_subcommand("stand", "the paper's calibration stand (the table of eq. (5)): a stand CSV");
  add_common(cmd, o->c, "stand CSV; - for stdout");
  cmd->add_option("--incs", o->plan.incs_deg, "nominal inclinations, deg (comma separated)")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--roll-step", o->plan.roll_step_deg, "roll (toolface) step between positions, deg")
      ->capture_default_str();
  cmd->add_option("--rolls", o->plan.n_rolls, "roll positions per inclination")
      ->check(whole_number(INT_MAX))
      ->capture_default_str();
  cmd->add_option("--roll-offset", o->plan.roll_offset_deg, "toolface of roll position 0, deg")->capture_default_str();
  cmd->add_option("--azimuth", o->plan.azimuth_deg, "azimuth of the stand's tilt plane, deg")->capture_default_str();
  cmd->add_option("--samples", o->plan.samples_per_position,
                  "rows per position (frames, or raw samples with --frame-samples 1)")
      ->check(whole_number())
      ->capture_default_str();
  cmd->add_option("--frame-samples", o->plan.frame_samples, "raw samples averaged into each row (1: raw samples)")
      ->check(whole_number())
      ->capture_default_str();
  cmd->add_option("--inc-error", o->plan.inc_setting_error_deg, "sd of the inclination setting error, deg")
      ->capture_default_str();
  cmd->add_option("--roll-jitter", o->plan.roll_jitter_deg, "sd of the roll positioning jitter, deg")
      ->capture_default_str();
  cmd->add_option("--settle", o->plan.settle_s, "seconds between roll positions")->capture_default_str();
  cmd->add_option("--tilt-change", o->plan.tilt_change_s, "seconds between inclination settings")
      ->capture_default_str();
  cmd->footer(
      fmt::format("Columns: station,tilt,roll,t,gx,gy,gz,bx,by,bz,set_inc,set_tf,set_azi. By default each position\n"
                  "is {} frames (rows) of {} raw samples (the paper's 'averaging in one position over 100 frames');\n"
                  "--frame-samples 1 writes raw samples. station T<tilt>R<roll> labels a position; set_* are the true\n"
                  "(not nominal) settings.",
                  o->plan.samples_per_position, o->plan.frame_samples));
  cmd->callback([o, &outputs] {
    simulate_to_csv(
        o->c, outputs, "stand", [&](const SensorModel& s) { return simulate_stand(s, o->plan, o->c.seed); },
        [&](csv::RowWriter& w, const auto& rows) {
          const StandPlan& p = o->plan;
          w.comment(
              fmt::format("plan: incs {} deg; {} rolls from {} deg step {} deg; azimuth {} deg; {} rows per position, "
                          "each the mean of {} raw samples; "
                          "inc setting error sd {} deg; roll jitter sd {} deg",
                          list_text(p.incs_deg), p.n_rolls, p.roll_offset_deg, p.roll_step_deg, p.azimuth_deg,
                          p.samples_per_position, p.frame_samples, p.inc_setting_error_deg, p.roll_jitter_deg));
          write_stand_rows(w, rows);
        });
  });
}

// ------------------------------------------------------------------ check --
void add_check(CLI::App* sim, OutputScope& outputs) {
  struct Opts {
    CommonOptions c;
    CheckPlan plan;
    bool no_clean = false;
  };
  auto o = std::make_shared<Opts>();
  auto* cmd = sim->add_subcommand("check", "check positions between the table's nodes (the paper's Figs. 6-7)");
  add_common(cmd, o->c, "check CSV; - for stdout");
  cmd->add_option("--incs", o->plan.incs_deg, "nominal inclinations, deg")->delimiter(',')->capture_default_str();
  cmd->add_option("--tfs", o->plan.tfs_deg, "nominal toolfaces, deg")->delimiter(',')->capture_default_str();
  cmd->add_option("--azimuths", o->plan.azimuths_deg, "azimuths, deg")->delimiter(',')->capture_default_str();
  cmd->add_option("--samples", o->plan.samples_per_position, "rows per position")
      ->check(whole_number())
      ->capture_default_str();
  cmd->add_option("--frame-samples", o->plan.frame_samples, "raw samples averaged into each row (1: raw samples)")
      ->check(whole_number())
      ->capture_default_str();
  cmd->add_option("--inc-error", o->plan.inc_setting_error_deg, "sd of the inclination setting error, deg")
      ->capture_default_str();
  cmd->add_option("--tf-jitter", o->plan.tf_jitter_deg, "sd of the toolface setting jitter, deg")
      ->capture_default_str();
  cmd->add_option("--settle", o->plan.settle_s, "seconds between toolface positions")->capture_default_str();
  cmd->add_option("--tilt-change", o->plan.tilt_change_s, "seconds between inclination settings")
      ->capture_default_str();
  cmd->add_flag("--no-clean", o->no_clean, "leave out the clean readings (a check file as a real stand writes it)");
  cmd->footer(
      "Columns as `simulate stand`, then gx_clean,gy_clean,gz_clean,bx_clean,by_clean,bz_clean: the\n"
      "position's noise-free reading (every systematic error, no noise), for the exact noise limit of\n"
      "`plumb evaluate`. Station A<azimuth>T<inc>R<tf> labels a position, tilt and roll index the\n"
      "inclination and toolface lists; set_* are the true settings.");
  cmd->callback([o, &outputs] {
    simulate_to_csv(
        o->c, outputs, "check", [&](const SensorModel& s) { return simulate_check(s, o->plan, o->c.seed); },
        [&](csv::RowWriter& w, const auto& rows) {
          const CheckPlan& p = o->plan;
          w.comment(fmt::format(
              "plan: incs {} deg; toolfaces {} deg; azimuths {} deg; {} rows per position, each the mean of {} "
              "raw samples; "
              "inc setting error sd {} deg; toolface jitter sd {} deg",
              list_text(p.incs_deg), list_text(p.tfs_deg), list_text(p.azimuths_deg), p.samples_per_position,
              p.frame_samples, p.inc_setting_error_deg, p.tf_jitter_deg));
          if (!o->no_clean)
            w.comment("*_clean: the position's reading without noise (every systematic error kept), in every row");
          write_stand_rows(w, rows, !o->no_clean);
        });
  });
}

// ----------------------------------------------------------------- tumble --
void add_tumble(CLI::App* sim, OutputScope& outputs) {
  struct Opts {
    CommonOptions c;
    TumblePlan plan;
  };
  auto o = std::make_shared<Opts>();
  auto* cmd = sim->add_subcommand(
      "tumble", "a base-calibration tumble: shots in many directions at several rolls each (plumb base's input)");
  add_common(cmd, o->c, "shots CSV; - for stdout");
  cmd->add_option("--directions", o->plan.directions,
                  "directions (groups): 14 = the six axis directions and the eight cube diagonals, else a Fibonacci "
                  "spiral over the sphere")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  cmd->add_option("--rolls", o->plan.rolls, "rolls per direction")->check(CLI::Range(2, 360))->capture_default_str();
  cmd->add_option("--free", o->plan.free_shots, "free shots in random directions (no group)")
      ->check(CLI::Range(0, 100000))
      ->capture_default_str();
  cmd->add_option("--bad-shots", o->plan.bad_shots, "shots taken off their group's direction (one per group)")
      ->check(CLI::Range(0, 10000))
      ->capture_default_str();
  cmd->add_option("--bad-shot-error", o->plan.bad_shot_deg, "how far a bad shot is off, deg")->capture_default_str();
  cmd->add_option("--direction-error", o->plan.direction_error_deg, "sd of a direction's setting, deg")
      ->capture_default_str();
  cmd->add_option("--roll-jitter", o->plan.roll_jitter_deg, "sd of a roll about its even spacing, deg")
      ->capture_default_str();
  cmd->add_option("--frame-samples", o->plan.frame_samples, "raw samples averaged into each shot")
      ->check(whole_number())
      ->capture_default_str();
  cmd->footer(
      "Columns: shot,group,t,gx,gy,gz,bx,by,bz,set_inc,set_tf,set_azi,bad: a shot's name, its group\n"
      "(D<direction>; empty for a free shot), time, reading, true orientation, and 1 for a bad shot.");
  cmd->callback([o, &outputs] {
    simulate_to_csv(
        o->c, outputs, "tumble", [&](const SensorModel& s) { return simulate_tumble(s, o->plan, o->c.seed); },
        [&](csv::RowWriter& w, const auto& shots) {
          const TumblePlan& p = o->plan;
          w.comment(
              fmt::format("plan: {} directions x {} rolls, {} free shots, {} bad shots ({} deg off); each shot "
                          "the mean of {} raw samples; direction error sd {} deg, roll jitter sd {} deg",
                          p.directions, p.rolls, p.free_shots, p.bad_shots, p.bad_shot_deg, p.frame_samples,
                          p.direction_error_deg, p.roll_jitter_deg));
          w.line("shot,group,t,gx,gy,gz,bx,by,bz,set_inc,set_tf,set_azi,bad");
          for (const TumbleShot& t : shots) {
            w.text(t.shot);
            w.text(t.group);
            w.number(t.t_s);
            write_reading_and_set(w, t.reading, t.set);
            w.integer(t.bad ? 1 : 0);
            w.end_row();
          }
        });
  });
}

// ------------------------------------------------------------- stationary --
void add_stationary(CLI::App* sim, OutputScope& outputs) {
  struct Opts {
    CommonOptions c;
    StationaryPlan plan;
  };
  auto o = std::make_shared<Opts>();
  auto* cmd = sim->add_subcommand("stationary", "a long stationary record at one orientation (the noise of eq. (4))");
  add_common(cmd, o->c, "samples CSV; - for stdout");
  cmd->add_option("--duration", o->plan.duration_s, "record length, s")->capture_default_str();
  cmd->add_option("--inc", o->plan.orientation.inc_deg, "inclination, deg")->capture_default_str();
  cmd->add_option("--tf", o->plan.orientation.tf_deg, "toolface, deg")->capture_default_str();
  cmd->add_option("--azi", o->plan.orientation.azi_deg, "azimuth, deg")->capture_default_str();
  cmd->footer("Columns: t,gx,gy,gz,bx,by,bz (one row per raw sample). The orientation is in a # comment.");
  cmd->callback([o, &outputs] {
    simulate_to_csv(
        o->c, outputs, "stationary", [&](const SensorModel& s) { return simulate_stationary(s, o->plan, o->c.seed); },
        [&](csv::RowWriter& w, const auto& rows) {
          const Orientation& q = o->plan.orientation;
          w.comment(fmt::format("orientation: set_inc {} deg, set_tf {} deg, set_azi {} deg; {} samples", q.inc_deg,
                                wrap_360(q.tf_deg), wrap_360(q.azi_deg), rows.size()));
          w.line("t,gx,gy,gz,bx,by,bz");
          for (const TimedSample& r : rows) {
            w.number(r.t_s);
            write_vec(w, r.reading.g);
            write_vec(w, r.reading.b);
            w.end_row();
          }
        });
  });
}

// ----------------------------------------------------------------- survey --
void add_survey(CLI::App* sim, OutputScope& outputs) {
  struct Opts {
    CommonOptions c;
    SurveyPlan plan;
  };
  auto o = std::make_shared<Opts>();
  auto* cmd = sim->add_subcommand("survey", "a logged near-vertical run, one row per frame");
  add_common(cmd, o->c, "samples CSV; - for stdout");
  SurveyPlan& p = o->plan;
  cmd->add_option("--md-start", p.md_start_m, "measured depth of the first frame, m")->capture_default_str();
  cmd->add_option("--length", p.length_m, "logged length, m")->capture_default_str();
  cmd->add_option("--md-step", p.md_step_m, "depth between frames, m")->capture_default_str();
  cmd->add_option("--samples", p.samples_per_frame, "raw samples averaged per frame")
      ->check(whole_number())
      ->capture_default_str();
  cmd->add_option("--inc-from", p.inc_start_deg, "inclination at the top, deg")->capture_default_str();
  cmd->add_option("--inc-to", p.inc_end_deg, "inclination at the bottom, deg")->capture_default_str();
  cmd->add_option("--inc-wobble", p.inc_wobble_deg, "amplitude of the inclination wobble, deg")->capture_default_str();
  cmd->add_option("--wobble-period", p.wobble_period_m, "period of the wobble, m")->capture_default_str();
  cmd->add_option("--azi-from", p.azi_start_deg, "azimuth at the top, deg")->capture_default_str();
  cmd->add_option("--azi-to", p.azi_end_deg, "azimuth at the bottom, deg")->capture_default_str();
  cmd->add_option("--tf-from", p.tf_start_deg, "toolface at the top, deg")->capture_default_str();
  cmd->add_option("--tf-turns", p.tf_turns_per_100m, "tool turns about its axis per 100 m")->capture_default_str();
  cmd->footer(
      "Columns: md,t,gx,gy,gz,bx,by,bz,set_inc,set_tf,set_azi; each row the mean of --samples raw\n"
      "samples (t their mean time). Profile: docs/simulator.md.");
  cmd->callback([o, &outputs] {
    simulate_to_csv(
        o->c, outputs, "survey", [&](const SensorModel& s) { return simulate_survey(s, o->plan, o->c.seed); },
        [&](csv::RowWriter& w, const auto& rows) {
          const SurveyPlan& q = o->plan;
          w.comment(
              fmt::format("plan: md {} m + {} m step {} m; {} samples per frame; inc {} -> {} deg (wobble {} deg, "
                          "period {} m); azi {} -> {} deg; tf from {} deg, {} turns per 100 m",
                          q.md_start_m, q.length_m, q.md_step_m, q.samples_per_frame, q.inc_start_deg, q.inc_end_deg,
                          q.inc_wobble_deg, q.wobble_period_m, q.azi_start_deg, q.azi_end_deg, q.tf_start_deg,
                          q.tf_turns_per_100m));
          w.line("md,t,gx,gy,gz,bx,by,bz,set_inc,set_tf,set_azi");
          for (const SurveyFrame& r : rows) {
            w.number(r.md_m);
            w.number(r.t_s);
            write_reading_and_set(w, r.reading, r.set);
            w.end_row();
          }
        });
  });
}

// ----------------------------------------------------------------- sensor --
void add_sensor(CLI::App* sim, OutputScope& outputs) {
  auto c = std::make_shared<CommonOptions>();
  auto* cmd = sim->add_subcommand("sensor", "write the sensor file (the built-in default, or --sensor checked)");
  input_file(
      cmd->add_option("--sensor", c->sensor_file, "sensor file to read and check; default: the built-in sensor"));
  cmd->add_flag("--ideal", c->ideal, "zero every error and noise term");
  output_file(cmd->add_option("-o,--output", c->output, "sensor JSON; - for stdout"))->capture_default_str();
  cmd->callback([c, &outputs] {
    naming_input_on_bad_alloc(c->sensor_file, [&] {  // the sensor file, when given, is the one input
      const SensorModel s = load_sensor(*c);
      AtomicOutput out(c->output, outputs);
      out.stream() << sensor_to_json(s);
      out.commit();
    });
  });
}

}  // namespace

void add_simulate(CLI::App& app, OutputScope& outputs) {
  auto* sim = app.add_subcommand("simulate", "a virtual inclinometer: stand, check, stationary and survey files");
  sim->require_subcommand(1);
  sim->footer(
      "The default sensor has the paper's noise and residual calibration errors (docs/simulator.md).\n"
      "Readings: gx,gy,gz in m/s^2, bx,by,bz in nT, tool axes (docs/conventions.md).");
  add_stand(sim, outputs);
  add_check(sim, outputs);
  add_tumble(sim, outputs);
  add_stationary(sim, outputs);
  add_survey(sim, outputs);
  add_sensor(sim, outputs);
}

}  // namespace plumb::cli
