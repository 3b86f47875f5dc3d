#include "bi_compare_rows.hpp"

#include "bigha/cli_support/stats.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace bigha::bench {
namespace {

using cli_support::percentile;

double share_above_one(const std::vector<double>& v) {
  int n = 0;
  for (double x : v) n += x > 1.0;
  return v.empty() ? NAN : static_cast<double>(n) / v.size();
}

// A statistic for the table: "-" where there was nothing to measure (no finite value), not "nan".
std::string shown(double x, int precision) {
  if (std::isnan(x)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", precision, x);
  return buf;
}
std::string pct(const std::vector<double>& v, double q, int precision) { return shown(percentile(v, q), precision); }

std::string num(double x) {
  if (std::isinf(x)) return "inf";
  std::ostringstream o;
  o.precision(10);
  o << x;
  return o.str();
}
double parse(const std::string& s) { return s == "inf" ? INFINITY : std::stod(s); }

}  // namespace

std::string to_csv(const CompareRow& r) {
  std::ostringstream o;
  o << r.problem << ',' << r.mode << ',' << r.planner << ',' << r.schedule << ',' << (r.solved ? 1 : 0) << ','
    << num(r.exp_first) << ',' << num(r.ms_first) << ',' << num(r.cost_first) << ',' << num(r.exp_best_ref) << ','
    << num(r.ms_best_ref) << ',' << num(r.best_cost) << ',' << num(r.expansions) << ',' << num(r.wall_ms) << ','
    << r.paths << ',' << r.valid_paths << ',' << r.executable_paths << ',' << num(r.join_attempts) << ','
    << num(r.join_successes);
  return o.str();
}

std::vector<CompareRow> read_rows(const std::string& csv_path) {
  std::vector<CompareRow> rows;
  std::ifstream in(csv_path);
  if (!in) return rows;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line.rfind("problem,", 0) == 0) continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) f.push_back(cell);
    if (f.size() != 18) throw std::runtime_error(csv_path + ":" + std::to_string(number) + ": expected 18 fields");
    CompareRow r;
    r.problem = std::stoi(f[0]);
    r.mode = f[1];
    r.planner = f[2];
    r.schedule = f[3];
    r.solved = f[4] == "1";
    r.exp_first = parse(f[5]);
    r.ms_first = parse(f[6]);
    r.cost_first = parse(f[7]);
    r.exp_best_ref = parse(f[8]);
    r.ms_best_ref = parse(f[9]);
    r.best_cost = parse(f[10]);
    r.expansions = parse(f[11]);
    r.wall_ms = parse(f[12]);
    r.paths = std::stoi(f[13]);
    r.valid_paths = std::stoi(f[14]);
    r.executable_paths = std::stoi(f[15]);
    r.join_attempts = parse(f[16]);
    r.join_successes = parse(f[17]);
    rows.push_back(r);
  }
  return rows;
}

std::set<int> complete_problems(const std::vector<CompareRow>& rows, const std::string& mode, int runs_per_problem) {
  std::map<int, int> count;
  for (const CompareRow& r : rows)
    if (r.mode == mode) ++count[r.problem];
  std::set<int> done;
  for (const auto& [p, n] : count)
    if (n >= runs_per_problem) done.insert(p);
  return done;
}

void print_summary(const std::vector<CompareRow>& rows, const std::string& mode, uint64_t budget) {
  // One entry per problem and run.
  std::map<int, std::map<std::string, CompareRow>> by_problem;
  for (const CompareRow& r : rows) {
    if (r.mode == mode) by_problem[r.problem][r.planner + "/" + r.schedule] = r;
  }
  const std::vector<std::string> runs = {"forward/lockstep", "backward/lockstep", "bi/lockstep", "bi/threads"};
  std::map<std::string, std::vector<double>> exp_first, ms_first, exp_best, ms_best, wall;
  std::vector<double> s_first, s_best, s_first_min, s_best_min, s_ms_first, term_lock, term_threads, threads_vs_lock;
  std::vector<double> attempts, successes;
  int feasible = 0, paths = 0, valid = 0, executable = 0, bi_paths = 0, bi_valid = 0;
  const double cap = 2.0 * static_cast<double>(budget);
  auto capped = [&](double x) { return std::isfinite(x) ? x : cap; };
  for (const auto& [problem, m] : by_problem) {
    bool all = true;
    for (const auto& r : runs) all = all && m.count(r);
    if (!all) continue;
    bool any = false;
    for (const auto& r : runs) any = any || m.at(r).solved;
    for (const auto& r : runs) {
      paths += m.at(r).paths;
      valid += m.at(r).valid_paths;
      executable += m.at(r).executable_paths;
    }
    if (!any) continue;
    ++feasible;
    for (const auto& r : runs) {
      exp_first[r].push_back(m.at(r).exp_first);
      ms_first[r].push_back(m.at(r).ms_first);
      exp_best[r].push_back(m.at(r).exp_best_ref);
      ms_best[r].push_back(m.at(r).ms_best_ref);
      wall[r].push_back(m.at(r).wall_ms);
    }
    const CompareRow &f = m.at("forward/lockstep"), &b = m.at("backward/lockstep"), &bi = m.at("bi/lockstep"),
                     &bt = m.at("bi/threads");
    bi_paths += bi.paths;
    bi_valid += bi.valid_paths;
    attempts.push_back(bi.join_attempts);
    successes.push_back(bi.join_successes);
    term_lock.push_back(bi.wall_ms / std::max(f.wall_ms, 1e-3));
    term_threads.push_back(bt.wall_ms / std::max(f.wall_ms, 1e-3));
    threads_vs_lock.push_back(bi.wall_ms / std::max(bt.wall_ms, 1e-3));
    if (bi.solved) {
      s_first.push_back(capped(f.exp_first) / capped(bi.exp_first));
      s_first_min.push_back(std::min(capped(f.exp_first), capped(b.exp_first)) / capped(bi.exp_first));
      if (std::isfinite(f.ms_first)) s_ms_first.push_back(f.ms_first / bi.ms_first);
      if (std::isfinite(bi.exp_best_ref)) {
        s_best.push_back(capped(f.exp_best_ref) / bi.exp_best_ref);
        s_best_min.push_back(std::min(capped(f.exp_best_ref), capped(b.exp_best_ref)) / bi.exp_best_ref);
      }
    }
  }
  std::printf("near-meet %s: %zu problems, %d solved by some planner, budget %llu expansions per direction\n",
              mode.c_str(), by_problem.size(), feasible, static_cast<unsigned long long>(budget));
  std::printf("%-18s %11s %11s %11s %11s %10s %10s %10s %10s %11s %7s\n", "planner", "exp first50", "exp first90",
              "exp best50", "exp best90", "ms first50", "ms first90", "ms best50", "ms best90", "ms end50", "solved");
  for (const auto& r : runs) {
    int solved = 0;
    for (double x : exp_first[r]) solved += std::isfinite(x);
    std::printf("%-18s %11s %11s %11s %11s %10s %10s %10s %10s %11s %4d/%d\n", r.c_str(),
                pct(exp_first[r], 0.5, 0).c_str(), pct(exp_first[r], 0.9, 0).c_str(), pct(exp_best[r], 0.5, 0).c_str(),
                pct(exp_best[r], 0.9, 0).c_str(), pct(ms_first[r], 0.5, 1).c_str(), pct(ms_first[r], 0.9, 1).c_str(),
                pct(ms_best[r], 0.5, 1).c_str(), pct(ms_best[r], 0.9, 1).c_str(), pct(wall[r], 0.5, 1).c_str(), solved,
                feasible);
  }
  std::printf("speedup vs forward (expansions):  first median %s (p(>1) %s), best median %s (p(>1) %s)\n",
              pct(s_first, 0.5, 2).c_str(), shown(share_above_one(s_first), 2).c_str(), pct(s_best, 0.5, 2).c_str(),
              shown(share_above_one(s_best), 2).c_str());
  std::printf("speedup vs min(F,B) (expansions): first median %s (p(>1) %s), best median %s (p(>1) %s)\n",
              pct(s_first_min, 0.5, 2).c_str(), shown(share_above_one(s_first_min), 2).c_str(),
              pct(s_best_min, 0.5, 2).c_str(), shown(share_above_one(s_best_min), 2).c_str());
  std::printf("speedup vs forward (wall time to the first solution, lockstep): median %s\n", pct(s_ms_first, 0.5, 2).c_str());
  std::printf("time to terminate, bi / forward: lockstep median %s max %s; threads median %s max %s\n",
              pct(term_lock, 0.5, 2).c_str(), pct(term_lock, 1.0, 2).c_str(), pct(term_threads, 0.5, 2).c_str(),
              pct(term_threads, 1.0, 2).c_str());
  std::printf("bi wall time lockstep / threads: median %s\n", pct(threads_vs_lock, 0.5, 2).c_str());
  std::printf("paths passing the validator: %d of %d (%.1f%%), executable %d (%.1f%%); bi lockstep %d of %d\n", valid,
              paths, paths ? 100.0 * valid / paths : 0.0, executable, paths ? 100.0 * executable / paths : 0.0, bi_valid,
              bi_paths);
  std::printf("joins per bi plan: attempts median %s p90 %s, successes median %s p90 %s\n", pct(attempts, 0.5, 0).c_str(),
              pct(attempts, 0.9, 0).c_str(), pct(successes, 0.5, 0).c_str(), pct(successes, 0.9, 0).c_str());
}

}  // namespace bigha::bench
