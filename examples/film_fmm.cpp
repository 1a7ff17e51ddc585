// film_fmm: the fast-marching solver from the command line, reading and writing .npy files.
//
//   film_fmm --mask M.npy --sources SRC.npy --out DIST.npy [--order 2] [--dx 1] [--query Q.npy]
//   film_fmm --phi PHI.npy [--speed S.npy] --out T.npy --repeat 20
//
// M: H×W uint8 or bool, nonzero = traversable. S: H×W float64 (or float32) speed, 0 = blocked.
// SRC, Q: K×2 int32 (row, col). PHI: H×W float64 level set. DIST: H×W float64, +inf where not
// reached. The solve time (median over --repeat solves, file I/O excluded) goes to stderr as
// `solve_ms=<float>` (wall clock), then `cpu_ms=<float>` (thread CPU time, robust on a loaded
// machine), the status and counts on the same line.
#include <film/fmm/fast_marching.hpp>
#include <film/io/npy.hpp>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <exception>
#include <optional>
#include <string>
#include <vector>

namespace {

const char* status_name(film::fmm_status s) {
  switch (s) {
    case film::fmm_status::complete: return "complete";
    case film::fmm_status::queries_frozen: return "queries_frozen";
    case film::fmm_status::capped: return "capped";
    case film::fmm_status::no_source: return "no_source";
  }
  return "?";
}

std::vector<film::cell> load_cells(const std::string& path) {
  const auto a = film::load_npy<std::int32_t, 2>(path);
  if (a.shape()[1] != 2)
    throw std::invalid_argument("film_fmm: '" + path + "': shape (" + std::to_string(a.shape()[0]) + ", " +
                                std::to_string(a.shape()[1]) + "), expected (K, 2) int32 rows of (row, col)");
  std::vector<film::cell> cells(a.shape()[0]);
  for (std::size_t k = 0; k < cells.size(); ++k) cells[k] = {a(k, 0), a(k, 1)};
  return cells;
}

xt::xtensor<std::uint8_t, 2> load_mask(const std::string& path) {
  const auto h = film::read_npy_header(path);
  if (h.dtype == "|b1") {
    const auto b = film::load_npy<bool, 2>(path);
    xt::xtensor<std::uint8_t, 2> m = xt::cast<std::uint8_t>(b);
    return m;
  }
  return film::load_npy<std::uint8_t, 2>(path);
}

xt::xtensor<double, 2> load_f64(const std::string& path) {
  const auto h = film::read_npy_header(path);
  if (h.dtype == "<f4") {
    const auto f = film::load_npy<float, 2>(path);
    xt::xtensor<double, 2> d = xt::cast<double>(f);
    return d;
  }
  return film::load_npy<double, 2>(path);
}

template <class Queue>
int run(const film::fmm_problem& pb, const film::fmm_options& opt, std::size_t rows, std::size_t cols, int repeat,
        const std::string& out_path, bool no_field) {
  film::fmm_workspace<Queue> ws(rows, cols);
  xt::xtensor<double, 2> out = xt::zeros<double>({rows, cols});
  // --no-field: solve into the workspace only, as FILM's navigator does (it reads the agent's
  // window with ws.value()); the field is copied to `out` once after the timed solves.
  const auto view = no_field ? film::strided_view<double, 2>{} : film::make_view(out.data(), rows, cols);
  std::vector<double> ms, cpu;
  film::fmm_result res;
  const auto thread_ms = [] {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
  };
  for (int k = 0; k < repeat; ++k) {
    const double c0 = thread_ms();
    const auto t0 = std::chrono::steady_clock::now();
    res = film::fast_marching(pb, opt, ws, view);
    const auto t1 = std::chrono::steady_clock::now();
    cpu.push_back(thread_ms() - c0);
    ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
  }
  const auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
  };
  std::fprintf(stderr, "solve_ms=%.6f cpu_ms=%.6f status=%s frozen=%zu unreached=%zu blocked=%zu max_value=%.17g\n",
               median(ms), median(cpu), status_name(res.status), res.frozen, res.unreached, res.blocked, res.max_value);
  if (no_field)
    for (std::size_t r = 0; r < rows; ++r)
      for (std::size_t c = 0; c < cols; ++c) out(r, c) = ws.value(r, c);
  if (!out_path.empty()) film::save_npy(out_path, out);
  return res.status == film::fmm_status::no_source ? 3 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"film_fmm: fast marching (Sethian 1996) on a 2-D grid; scikit-fmm-compatible by default"};
  std::string mask_path, speed_path, sources_path, phi_path, query_path, out_path, queue = "heap";
  film::fmm_options opt;
  int repeat = 1, buckets = 64;
  bool textbook = false, no_field = false;
  app.add_option("--mask", mask_path, "H×W uint8/bool traversable mask (1 = traversable)");
  app.add_option("--speed", speed_path, "H×W float64/float32 speed (> 0; 0 = blocked): travel time");
  app.add_option("--sources", sources_path, "K×2 int32 source cells (row, col)");
  app.add_option("--phi", phi_path, "H×W float64 level set: signed distance to its zero contour");
  CLI::Option* query_opt = app.add_option("--query", query_path, "K×2 int32 query cells: stop once they are all frozen");
  app.add_option("--out", out_path, "output H×W float64 .npy (+inf = not reached)");
  app.add_option("--order", opt.order, "upwind order, 1 or 2")->check(CLI::IsMember({1, 2}));
  app.add_option("--dx", opt.dx, "cell edge length");
  app.add_option("--cap", opt.max_distance, "distance cap (scikit-fmm's narrow)");
  app.add_option("--repeat", repeat, "solve R times and print the median time")->check(CLI::PositiveNumber);
  app.add_option("--queue", queue,
                 "heap (exact, scikit-fmm order; a 4-ary heap), binary-heap (exact, the binary heap: same values), "
                 "untidy (O(1) buckets) or linked (the untidy queue with linked entries, same pop order)")
      ->check(CLI::IsMember({"heap", "binary-heap", "untidy", "linked"}));
  app.add_option("--buckets", buckets, "buckets per key step of the untidy queue (8, 16, 32, 64 = the default)")
      ->check(CLI::IsMember({8, 16, 32, 64}));
  app.add_flag("--heuristic", opt.heuristic, "FMM*: order by value + weighted straight-line bound to the queries");
  app.add_option("--heuristic-weight", opt.heuristic_weight, "FMM* weight in (0, 1]");
  app.add_flag("--query-level", opt.complete_query_level,
               "with --query: go on until every cell up to the queries' largest value is frozen "
               "(fmm_options::complete_query_level)")
      ->needs(query_opt);
  app.add_flag("--unblock-sources", opt.unblock_sources, "sources on blocked cells become traversable (FILM)");
  app.add_flag("--textbook", textbook, "textbook order-2 rule instead of scikit-fmm's (see fmm_options::skfmm_rule)");
  app.add_flag("--no-field", no_field,
               "time the solve without copying the H×W field (values stay in the workspace, as in the navigator)");
  CLI11_PARSE(app, argc, argv);
  opt.skfmm_rule = !textbook;

  try {
    if (sources_path.empty() == phi_path.empty()) throw std::invalid_argument("film_fmm: give exactly one of --sources and --phi");
    std::optional<xt::xtensor<std::uint8_t, 2>> mask;
    std::optional<xt::xtensor<double, 2>> speed, phi;
    std::vector<film::cell> sources, queries;
    std::size_t rows = 0, cols = 0;
    const auto take_shape = [&](std::size_t r, std::size_t c, const std::string& what) {
      if (rows == 0) {
        rows = r;
        cols = c;
      } else if (r != rows || c != cols) {
        throw std::invalid_argument("film_fmm: " + what + " has shape (" + std::to_string(r) + ", " + std::to_string(c) +
                                    "), expected (" + std::to_string(rows) + ", " + std::to_string(cols) + ")");
      }
    };
    film::fmm_problem pb;
    if (!mask_path.empty()) {
      mask = load_mask(mask_path);
      take_shape(mask->shape()[0], mask->shape()[1], "--mask " + mask_path);
      pb.traversable = film::make_view(static_cast<const std::uint8_t*>(mask->data()), rows, cols);
    }
    if (!speed_path.empty()) {
      speed = load_f64(speed_path);
      take_shape(speed->shape()[0], speed->shape()[1], "--speed " + speed_path);
      pb.speed = film::make_view(static_cast<const double*>(speed->data()), rows, cols);
    }
    if (!phi_path.empty()) {
      phi = load_f64(phi_path);
      take_shape(phi->shape()[0], phi->shape()[1], "--phi " + phi_path);
      pb.phi = film::make_view(static_cast<const double*>(phi->data()), rows, cols);
    }
    if (rows == 0) throw std::invalid_argument("film_fmm: the grid size comes from --mask, --speed or --phi; none given");
    if (!sources_path.empty()) {
      sources = load_cells(sources_path);
      pb.sources = sources;
    }
    if (!query_path.empty()) {
      queries = load_cells(query_path);
      pb.queries = queries;
    }
    if (queue == "heap") return run<film::heap_queue>(pb, opt, rows, cols, repeat, out_path, no_field);
    if (queue == "binary-heap") return run<film::binary_heap_queue>(pb, opt, rows, cols, repeat, out_path, no_field);
    if (queue == "linked") return run<film::untidy_linked_queue>(pb, opt, rows, cols, repeat, out_path, no_field);
    switch (buckets) {  // buckets per key step of the untidy queue (measurements; the library's default is 64)
      case 8: return run<film::basic_untidy_array_queue<8>>(pb, opt, rows, cols, repeat, out_path, no_field);
      case 16: return run<film::basic_untidy_array_queue<16>>(pb, opt, rows, cols, repeat, out_path, no_field);
      case 32: return run<film::basic_untidy_array_queue<32>>(pb, opt, rows, cols, repeat, out_path, no_field);
      default: return run<film::untidy_queue>(pb, opt, rows, cols, repeat, out_path, no_field);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "film_fmm: error: %s\n", e.what());
    return 2;
  }
}
