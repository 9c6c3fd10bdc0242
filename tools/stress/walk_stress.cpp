// walk_stress: the long stress run of the walk (see walk_stress.h for what is checked
// and why the tolerances are what they are).
//
//   walk_stress [--starts N] [--crossings M] [--seed S] [--field face|linear|vertex|galerkin|all]
//               [--first K] [--json] [--slow SECONDS] [--max-seconds T]
//
// N starts in all (default 1e6) spread round-robin over the stress meshes and the chosen
// field models, M crossings each (default 1e4). Start k uses its own generator (seed, k),
// so `--first k --starts 1` reruns it alone. --max-seconds T cuts the run after the start
// that passes T seconds of wall time (the report says how many starts were made). Prints a table (or JSON with --json), a
// progress line on stderr when it is a terminal, and the first failures; exit 0 when
// every invariant held (--slow T: also name every start that took over T s), 1 when one did not, 2 for a usage error.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "walk_stress.h"

using namespace gg;
using namespace gg::stress;

namespace {

[[noreturn]] void usage(const char* msg) {
  std::fprintf(stderr,
               "walk_stress: %s\nusage: walk_stress [--starts N] [--crossings M] [--seed S] "
               "[--field face|linear|vertex|galerkin|all] [--first K] [--json] [--slow SECONDS] [--max-seconds T]\n",
               msg);
  std::exit(2);
}

std::uint64_t parse_count(const char* s, const char* what) {
  char* end = nullptr;
  const double v = std::strtod(s, &end);  // accepts 1e6
  if (end == s || *end != '\0' || !(v >= 0) || v > 1e18 || v != std::floor(v))
    usage((std::string("bad ") + what + " '" + s + "'").c_str());
  return std::uint64_t(v);
}

}  // namespace

int main(int argc, char** argv) {
  std::uint64_t starts = 1000000, crossings = 10000, seed = 1, first = 0;
  std::string field = "all";
  bool json = false;
  double slow_seconds = 1e300, max_seconds = 1e300;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> const char* {
      if (i + 1 >= argc) usage((a + " needs a value").c_str());
      return argv[++i];
    };
    if (a == "--starts") starts = parse_count(value(), "--starts");
    else if (a == "--crossings") crossings = parse_count(value(), "--crossings");
    else if (a == "--seed") seed = parse_count(value(), "--seed");
    else if (a == "--first") first = parse_count(value(), "--first");
    else if (a == "--field") field = value();
    else if (a == "--json") json = true;
    else if (a == "--max-seconds") max_seconds = std::strtod(value(), nullptr);
    else if (a == "--slow") slow_seconds = std::strtod(value(), nullptr);
    else if (a == "-h" || a == "--help") usage("help");
    else usage(("unknown option '" + a + "'").c_str());
  }
  std::vector<std::size_t> models;
  try {
    for (FieldModelKind k : parse_field_model_kinds(field))
      for (std::size_t m = 0; m < kAllModels.size(); ++m)
        if (kAllModels[m] == k) models.push_back(m);
  } catch (const UsageError& e) {
    usage(e.what());
  }

  const auto scenes = build_scenes();
  const std::size_t nm = scenes.size(), nk = models.size();
  std::vector<Tally> tally(nm * kAllModels.size());
  const bool progress = isatty(2);
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  auto last_print = t0;
  std::uint64_t total_crossings = 0, failures = 0;
  InvariantSink sink;
  std::uint64_t made = 0;
  for (std::uint64_t k = first; k < first + starts; ++k, ++made) {
    if (std::chrono::duration<double>(Clock::now() - t0).count() > max_seconds) break;
    const std::size_t mi = k % nm, model = models[(k / nm) % nk];
    const Scene& sc = *scenes[mi];
    std::mt19937_64 rng = start_rng(seed, k);
    const StartSpec spec = random_start(sc, model, rng);
    const auto s0 = Clock::now();
    const StartOutcome o = run_start(sc, model, spec, crossings, sink);
    const auto s1 = Clock::now();
    Tally& t = tally[mi * kAllModels.size() + model];
    t.add(o, kAllModels[model]);
    t.seconds += std::chrono::duration<double>(s1 - s0).count();
    total_crossings += o.result.crossings;
    if (!o.failure.empty() && ++failures <= 20)
      std::fprintf(stderr, "%sFAIL start %llu (%s, %s, L %.6g, m %.4g, |g| %.4g, %s): %s (%s after %llu crossings)\n",
                   progress ? "\n" : "", static_cast<unsigned long long>(k), sc.info.name.c_str(),
                   to_string(kAllModels[model]), spec.disk.spin_momentum, spec.disk.mass, norm(spec.gravity),
                   to_string(spec.boundary), o.failure.c_str(), to_string(o.result.stop_reason),
                   static_cast<unsigned long long>(o.result.crossings));
    const double took = std::chrono::duration<double>(s1 - s0).count();
    if (took > slow_seconds)
      std::fprintf(stderr, "%sslow start %llu (%s, %s, L %.6g, m %.4g, |v| %.4g, |g| %.4g): %.2f s, %s after %llu crossings\n",
                   progress ? "\n" : "", static_cast<unsigned long long>(k), sc.info.name.c_str(),
                   to_string(kAllModels[model]), spec.disk.spin_momentum, spec.disk.mass, std::abs(spec.velocity),
                   norm(spec.gravity), took, to_string(o.result.stop_reason),
                   static_cast<unsigned long long>(o.result.crossings));
    if (progress && s1 - last_print > std::chrono::milliseconds(500)) {
      last_print = s1;
      const double el = std::chrono::duration<double>(s1 - t0).count();
      std::fprintf(stderr, "\r%llu/%llu starts, %.3e crossings, %.3e crossings/s, %llu failures, %.0f s   ",
                   static_cast<unsigned long long>(k - first + 1), static_cast<unsigned long long>(starts),
                   double(total_crossings), total_crossings / el, static_cast<unsigned long long>(failures), el);
    }
  }
  if (progress) std::fprintf(stderr, "\n");
  const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();

  Tally all;
  for (const Tally& t : tally) all.merge(t);
  auto stops_json = [](const Tally& t) {
    std::string s = "{";
    for (int r = 0; r < 6; ++r) {
      if (s.size() > 1) s += ", ";
      s += std::string("\"") + to_string(StopReason(r)) + "\": " + std::to_string(t.stops[r]);
    }
    return s + "}";
  };
  auto row_json = [&](const Tally& t) {
    char buf[1024];
    std::snprintf(buf, sizeof buf,
                  "\"starts\": %llu, \"crossings\": %llu, \"vertex_events\": %llu, \"boundary_events\": %llu, "
                  "\"failures\": %llu, \"grazing_stalls\": %llu, \"seconds\": %.3f, \"crossings_per_second\": %.4g, "
                  "\"worst_outside_diameters\": %.3e, \"worst_barycentric\": %.3e, \"worst_energy_exact\": %.3e, "
                  "\"worst_energy_ode\": %.3e, \"worst_energy_ode_per_unit\": %.3e, \"worst_speed_no_gravity\": "
                  "%.3e, \"worst_midpoint_diameters\": %.3e, \"max_zero_time_run\": %d, \"stops\": %s",
                  static_cast<unsigned long long>(t.starts), static_cast<unsigned long long>(t.crossings),
                  static_cast<unsigned long long>(t.vertex_events), static_cast<unsigned long long>(t.boundary_events),
                  static_cast<unsigned long long>(t.failures), static_cast<unsigned long long>(t.grazing_stalls),
                  t.seconds, t.seconds > 0 ? t.crossings / t.seconds : 0.0,
                  t.worst_outside, t.worst_bary, t.worst_energy_exact, t.worst_energy_ode, t.worst_ode_per_unit,
                  t.worst_speed, t.worst_midpoint, t.max_zero_run, stops_json(t).c_str());
    return std::string(buf);
  };
  if (json) {
    std::printf("{\"seed\": %llu, \"first\": %llu, \"starts_asked\": %llu, \"starts_made\": %llu, "
                "\"crossings_per_start\": %llu, \"elapsed_seconds\": %.3f,\n",
                static_cast<unsigned long long>(seed), static_cast<unsigned long long>(first),
                static_cast<unsigned long long>(starts), static_cast<unsigned long long>(made),
                static_cast<unsigned long long>(crossings), elapsed);
    std::printf(" \"tolerances\": {\"in_face_diameters\": %g, \"energy_exact\": %g, \"energy_ode_per_unit\": %g},\n",
                kInFaceTolerance, kExactEnergyTolerance, kOdeEnergyPerUnit);
    std::printf(" \"total\": {%s},\n \"meshes\": [", row_json(all).c_str());
    for (std::size_t mi = 0; mi < nm; ++mi) {
      Tally mt;
      for (std::size_t m = 0; m < kAllModels.size(); ++m) mt.merge(tally[mi * kAllModels.size() + m]);
      std::printf("%s\n  {\"name\": \"%s\", \"closed\": %s, \"faces\": %u, %s, \"models\": {", mi ? "," : "",
                  scenes[mi]->info.name.c_str(), scenes[mi]->info.closed ? "true" : "false",
                  scenes[mi]->mesh.num_faces(), row_json(mt).c_str());
      bool firstm = true;
      for (std::size_t m : models) {
        std::printf("%s\n    \"%s\": {%s}", firstm ? "" : ",", to_string(kAllModels[m]),
                    row_json(tally[mi * kAllModels.size() + m]).c_str());
        firstm = false;
      }
      std::printf("}}");
    }
    std::printf("\n ]\n}\n");
  } else {
    std::printf("walk_stress: seed %llu, %llu of %llu starts from %llu, %llu crossings each, %.1f s\n",
                static_cast<unsigned long long>(seed), static_cast<unsigned long long>(made),
                static_cast<unsigned long long>(starts),
                static_cast<unsigned long long>(first), static_cast<unsigned long long>(crossings), elapsed);
    std::printf("tolerances: in face %g diameters, energy %g (face, vertex), %g per crossing or radian (linear, galerkin)\n",
                kInFaceTolerance, kExactEnergyTolerance, kOdeEnergyPerUnit);
    std::printf("%-14s %-9s %8s %11s %10s %8s %9s %9s %9s %9s %9s %9s %5s %5s  stops\n", "mesh", "model", "starts",
                "crossings", "cross/s", "vertex", "outside", "midpoint", "bary", "E exact", "E ode", "E/unit", "zrun",
                "fail");
    auto row = [&](const std::string& mesh, const char* model, const Tally& t) {
      std::string stops;
      for (int r = 0; r < 6; ++r)
        if (t.stops[r]) stops += std::string(" ") + to_string(StopReason(r)) + "=" + std::to_string(t.stops[r]);
      std::printf("%-14s %-9s %8llu %11.4e %10.3e %8llu %9.2e %9.2e %9.2e %9.2e %9.2e %9.2e %5d %5llu %s\n",
                  mesh.c_str(), model, static_cast<unsigned long long>(t.starts), double(t.crossings),
                  t.seconds > 0 ? t.crossings / t.seconds : 0.0, static_cast<unsigned long long>(t.vertex_events),
                  t.worst_outside, t.worst_midpoint, t.worst_bary, t.worst_energy_exact,
                  t.worst_energy_ode, t.worst_ode_per_unit, t.max_zero_run,
                  static_cast<unsigned long long>(t.failures), stops.c_str());
    };
    for (std::size_t mi = 0; mi < nm; ++mi)
      for (std::size_t m : models) row(scenes[mi]->info.name, to_string(kAllModels[m]), tally[mi * kAllModels.size() + m]);
    row("total", "", all);
    std::printf("total: %llu starts, %.4e crossings, %.3e crossings/s (walk time %.1f s), %llu failures\n",
                static_cast<unsigned long long>(all.starts), double(all.crossings),
                all.seconds > 0 ? all.crossings / all.seconds : 0.0, all.seconds,
                static_cast<unsigned long long>(all.failures));
  }
  return failures ? 1 : 0;
}
