// `bigha-experiments sample`: the seeded problem sets. Each map gets a share of the system's
// problems, drawn with bench/problem_sampler.hpp from seed + map position; the rows interleave
// the maps so that any prefix (a smoke subset) covers every map.
#include <cstdio>
#include <filesystem>

#include "../problem_sampler.hpp"
#include "commands.hpp"
#include "study_data.hpp"

namespace bigha::experiments {

int sample_command(const CommonArgs& args) {
  const LoadedStudy study = load_study(args.study_path);
  const std::vector<SystemData> systems = load_maps(study, args.data_dir);
  for (const SystemData& d : systems) {
    const System& s = *d.spec;
    // Round-robin sequence of map positions, each repeated by its share.
    std::vector<int> cycle;
    for (int m = 0; m < s.maps_size(); ++m)
      for (int k = 0; k < std::max(1, s.maps(m).share()); ++k) cycle.push_back(m);
    std::vector<int> owner(static_cast<std::size_t>(std::max(0, s.problems())));
    std::vector<int> count(static_cast<std::size_t>(s.maps_size()), 0);
    for (std::size_t i = 0; i < owner.size(); ++i) ++count[owner[i] = cycle[i % cycle.size()]];
    std::vector<std::vector<bench::SampledProblem>> drawn(static_cast<std::size_t>(s.maps_size()));
    for (int m = 0; m < s.maps_size(); ++m) {
      const MapSnapshotPtr& map = d.maps.at(s.maps(m).name());
      // A state must pass the facade's own validation (limits, slopes), not only the footprint check.
      auto accept = [&](const std::vector<double>& x) {
        PlanProblem p = to_plan_problem(s, ProblemRow{0, s.maps(m).name(), x, x});
        return validate_problem(*map, p, PlanOptions{}).ok();
      };
      drawn[m] = bench::sample_problems(map, s.model(), count[m], s.seed() + 1000003ull * static_cast<uint64_t>(m),
                                        s.min_distance_m() > 0 ? s.min_distance_m() : 20.0, Footprint{}, accept);
    }
    std::vector<ProblemRow> rows;
    std::vector<std::size_t> next(static_cast<std::size_t>(s.maps_size()), 0);
    for (std::size_t i = 0; i < owner.size(); ++i) {
      const int m = owner[i];
      const bench::SampledProblem& p = drawn[m][next[m]++];
      rows.push_back(ProblemRow{static_cast<int>(i), s.maps(m).name(), p.start, p.goal});
    }
    const std::string path = study.problem_path(s);
    std::filesystem::create_directories(std::filesystem::path(path).parent_path());
    write_problem_file(path,
                       {"bigha-experiments sample --study " + std::filesystem::path(args.study_path).filename().string() +
                            ": system " + s.name() + ", model " + s.model() + ", seed " + std::to_string(s.seed()) + ", " +
                            std::to_string(rows.size()) + " problems",
                        "start and goal collision free (2.6 m x 1.6 m footprint) and at least " +
                            std::to_string(s.min_distance_m() > 0 ? s.min_distance_m() : 20.0) + " m apart; " +
                            "feasibility is decided by the planners of the study"},
                       rows);
    std::printf("%s: %zu problems -> %s\n", s.name().c_str(), rows.size(), path.c_str());
  }
  return 0;
}

}  // namespace bigha::experiments
