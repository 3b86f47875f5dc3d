#include "plan_args.hpp"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace bigha::cli {
namespace {

double parse_number(const std::string& flag, std::string_view text) {
  double v = 0;
  const char* end = text.data() + text.size();
  auto [p, ec] = std::from_chars(text.data(), end, v);
  if (ec != std::errc() || p != end) throw UsageError(flag + ": '" + std::string(text) + "' is not a number");
  if (!std::isfinite(v)) throw UsageError(flag + ": " + std::string(text) + " is not a finite number");
  return v;
}

std::vector<double> parse_list(const std::string& flag, const std::string& text) {
  std::vector<double> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = text.find(',', start);
    const std::size_t stop = comma == std::string::npos ? text.size() : comma;
    out.push_back(parse_number(flag, std::string_view(text).substr(start, stop - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

uint64_t parse_count(const std::string& flag, const std::string& text) {
  uint64_t v = 0;
  auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || p != text.data() + text.size())
    throw UsageError(flag + ": '" + text + "' is not a non-negative integer");
  return v;
}

}  // namespace

std::string plan_usage() {
  return R"(usage: bigha plan [--map FILE [--resolution M_PER_CELL] [--allow-unknown] | --builtin city|terrain]
                  [--model point2d|kinematic_car|kinodynamic_car|hovercraft]
                  [--start x,y,theta[,...]] [--goal x,y,theta[,...]]
                  [--tolerance ALONG_M,CROSS_M,HEADING_RAD[,SPEED_MPS]] [--footprint LENGTH_M,WIDTH_M]
                  [--start-tolerance ALONG_M,CROSS_M,HEADING_RAD[,SPEED_MPS]]
                  [--planner forward|backward|bi] [--schedule lockstep|threads] [--near-meet exact|paper]
                  [--variant igha|hastar|hastar-m] [--fixed-level L] [--levels N]
                  [--lcr a,b,c[,...]] [--hysteresis N|inf] [--goal-samples N] [--seed N]
                  [--max-expansions N] [--max-total-expansions N] [--deadline-ms T]
                  [--png out.png] [--json] [--path-out FILE.json]
                  [--daemon --map-id ID [--domain-id N] [--timeout S] [--security DIR]]
States are in metres, radians and metres per second in REP 103: x east (right on the map's picture),
y north (up), theta counter-clockwise from +x. The map's origin is its lower-left corner: map.yaml's
`origin`, (0, 0) for .map, .png, .pgm and .npy files. Unknown cells of a map.yaml are obstacles unless
--allow-unknown. Without --map the embedded generated map is used (no files needed) with
its demo start and goal. --max-expansions is per direction (default 50000; 0 = unlimited).
--start-tolerance: where the backward search may stop around the start (default 0,0,0,0: the start
state itself); every path still begins at the exact start. --near-meet exact (default): the two
searches join through an exact motion of the model, so every path is drivable; paper: the paper's
straight bridges within the LCR (for reproduction; such solutions say "executable": false).
--path-out FILE writes the best path as JSON: model, cost, cost_unit, executable and its states
with the model's own keys (t, x, y[, theta][, v][, vx, vy, omega]; s, m, rad, m/s, rad/s).
--security DIR plans through a daemon in secure mode (DDS Security) with the certificate, key, CAs
and signed governance and permissions in DIR (scripts/make_security_ca.sh makes a test set).
)";
}

PlanArgs parse_plan_args(const std::vector<std::string>& args) {
  PlanArgs a;
  if (const char* env = std::getenv("BIGHA_DOMAIN_ID")) {
    a.domain_id = static_cast<int>(parse_count("BIGHA_DOMAIN_ID", env));
  }
  bool model_given = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& flag = args[i];
    auto value = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw UsageError(flag + " needs a value");
      return args[++i];
    };
    if (flag == "--map") {
      a.map_path = value();
    } else if (flag == "--resolution") {
      a.resolution_m = parse_number(flag, value());
      if (a.resolution_m <= 0) throw UsageError("--resolution must be a positive number of metres per cell");
    } else if (flag == "--allow-unknown") {
      a.allow_unknown = true;
    } else if (flag == "--builtin") {
      a.builtin_map = value();
      if (a.builtin_map != "city" && a.builtin_map != "terrain") throw UsageError("--builtin takes city or terrain");
    } else if (flag == "--model") {
      a.problem.model = value();
      model_given = true;
      if (model_state_dim(a.problem.model) == 0) throw UsageError("--model: unknown model '" + a.problem.model + "'");
    } else if (flag == "--start") {
      a.problem.start = parse_list(flag, value());
      a.have_start = true;
    } else if (flag == "--goal") {
      a.problem.goal = parse_list(flag, value());
      a.have_goal = true;
    } else if (flag == "--tolerance") {
      const auto t = parse_list(flag, value());
      if (t.size() < 3 || t.size() > 4) throw UsageError("--tolerance takes ALONG_M,CROSS_M,HEADING_RAD[,SPEED_MPS]");
      a.problem.tolerance.along_track_m = t[0];
      a.problem.tolerance.cross_track_m = t[1];
      a.problem.tolerance.heading_rad = t[2];
      if (t.size() == 4) a.problem.tolerance.speed_mps = t[3];
    } else if (flag == "--start-tolerance") {
      const auto t = parse_list(flag, value());
      if (t.size() < 3 || t.size() > 4) throw UsageError("--start-tolerance takes ALONG_M,CROSS_M,HEADING_RAD[,SPEED_MPS]");
      for (double v : t)
        if (v < 0) throw UsageError("--start-tolerance values must be >= 0 (metres, metres, radians, metres per second)");
      a.problem.start_tolerance.along_track_m = t[0];
      a.problem.start_tolerance.cross_track_m = t[1];
      a.problem.start_tolerance.heading_rad = t[2];
      if (t.size() == 4) a.problem.start_tolerance.speed_mps = t[3];
    } else if (flag == "--near-meet") {
      const auto m = parse_near_meet_mode(value());
      if (!m) throw UsageError("--near-meet takes exact or paper");
      a.options.near_meet = *m;
    } else if (flag == "--path-out") {
      a.path_out = value();
      if (a.path_out.empty()) throw UsageError("--path-out needs a file name");
    } else if (flag == "--footprint") {
      const auto f = parse_list(flag, value());
      if (f.size() != 2 || f[0] <= 0 || f[1] <= 0) throw UsageError("--footprint takes LENGTH_M,WIDTH_M (positive)");
      a.problem.footprint.length_m = f[0];
      a.problem.footprint.width_m = f[1];
    } else if (flag == "--planner") {
      const auto k = parse_planner_kind(value());
      if (!k) throw UsageError("--planner takes forward, backward or bi");
      a.options.planner = *k;
    } else if (flag == "--schedule") {
      const auto s = parse_schedule(value());
      if (!s) throw UsageError("--schedule takes lockstep or threads");
      a.options.schedule = *s;
    } else if (flag == "--variant") {
      const std::string& v = value();
      if (v == "igha") a.options.variant = SearchVariant::kIgha;
      else if (v == "hastar") a.options.variant = SearchVariant::kHybridAStar;
      else if (v == "hastar-m") a.options.variant = SearchVariant::kRestartPerLevel;
      else throw UsageError("--variant takes igha, hastar or hastar-m");
    } else if (flag == "--fixed-level") {
      a.options.fixed_level = static_cast<int>(parse_count(flag, value()));
    } else if (flag == "--levels") {
      a.options.num_levels = static_cast<int>(parse_count(flag, value()));
    } else if (flag == "--lcr") {
      a.options.lcr = parse_list(flag, value());
    } else if (flag == "--hysteresis") {
      const std::string& v = value();
      a.options.hysteresis = (v == "inf" || v == "infinity") ? -1 : static_cast<int>(parse_count(flag, v));
    } else if (flag == "--goal-samples") {
      a.options.goal_samples = static_cast<int>(parse_count(flag, value()));
    } else if (flag == "--seed") {
      a.options.seed = parse_count(flag, value());
    } else if (flag == "--max-expansions") {
      a.options.max_expansions_per_direction = parse_count(flag, value());
    } else if (flag == "--max-total-expansions") {
      a.options.max_expansions_total = parse_count(flag, value());
    } else if (flag == "--deadline-ms") {
      a.options.deadline_ms = parse_number(flag, value());
      if (a.options.deadline_ms < 0) throw UsageError("--deadline-ms must not be negative");
    } else if (flag == "--png") {
      a.png_path = value();
    } else if (flag == "--json") {
      a.json = true;
    } else if (flag == "--daemon") {
      a.daemon = true;
    } else if (flag == "--map-id") {
      a.map_id = value();
    } else if (flag == "--domain-id") {
      a.domain_id = static_cast<int>(parse_count(flag, value()));
      if (a.domain_id > 232) throw UsageError("--domain-id must be in 0..232");
    } else if (flag == "--timeout") {
      a.timeout_s = parse_number(flag, value());
    } else if (flag == "--security") {
      a.security_dir = value();
      if (a.security_dir.empty()) throw UsageError("--security needs a folder");
    } else if (flag == "--help" || flag == "-h") {
      throw UsageError(plan_usage());
    } else {
      throw UsageError("unknown option '" + flag + "' (see bigha plan --help)");
    }
  }
  if (!a.security_dir.empty() && !a.daemon) throw UsageError("--security applies only with --daemon (offline planning uses no DDS)");
  if (!model_given && a.map_path.empty() && a.builtin_map == "terrain") a.problem.model = "kinodynamic_car";
  return a;
}

}  // namespace bigha::cli
