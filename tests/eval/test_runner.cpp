// The episode runner with a fake deterministic episode function: thread-count independence, resume
// (including a truncated last line), sharding, malformed files, exceptions and the progress bar.
#include <film/eval/runner.hpp>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "support/data.hpp"
#include "support/film_catch.hpp"
#include "support/scratch_dir.hpp"

using Catch::Matchers::Contains;
using film::episode_context;
using film::episode_result;

namespace {
// A deterministic function of the context, which sleeps a pseudo-random 0–1.5 ms so that episodes
// finish out of order on several threads.
episode_result fake_episode(const episode_context& ctx) {
  film::rng g(ctx.seed);
  episode_result r;
  r.id = "fake/" + std::to_string(ctx.index);
  r.type = film::all_task_types[film::uniform_index(g, film::task_type_count)];
  r.total = static_cast<std::uint32_t>(1 + film::uniform_index(g, 4));
  r.satisfied = static_cast<std::uint32_t>(film::uniform_index(g, r.total + 1));
  r.success = r.satisfied == r.total;
  r.mode = r.success ? film::error_mode::success : film::all_error_modes[1 + film::uniform_index(g, 6)];
  r.steps = static_cast<std::uint32_t>(1 + film::uniform_index(g, 1000));
  r.expert_length = static_cast<std::uint32_t>(1 + film::uniform_index(g, 100));
  r.failures = static_cast<std::uint32_t>(film::uniform_index(g, 11));
  r.extra["draw"] = film::uniform_unit(g);
  std::this_thread::sleep_for(std::chrono::microseconds(film::uniform_index(g, 1500)));
  return r;
}

// Every scratch folder of this file: <temp>/film_test_eval_runner_<pid>_<name>.
struct scratch_dir : film::testing::scratch_dir {
  explicit scratch_dir(const std::string& name) : film::testing::scratch_dir("eval_runner", name) {}
};
std::vector<std::string> read_lines(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}
void write_text(const std::filesystem::path& p, const std::string& s) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << s;
}
std::string line_of(const episode_result& r) { return film::to_json(r).dump(); }

// Wraps fake_episode and records which episodes were run.
struct recording {
  std::mutex m;
  std::vector<std::size_t> ran;
  episode_result operator()(const episode_context& ctx) {
    {
      const std::lock_guard lock(m);
      ran.push_back(ctx.index);
    }
    return fake_episode(ctx);
  }
};
}  // namespace

TEST_CASE("runner: shard parsing", "[eval][runner]") {
  CHECK(film::shard::parse("0/1") == film::shard{0, 1});
  CHECK(film::shard::parse("2/3") == film::shard{2, 3});
  CHECK_THROWS_WITH(film::shard::parse("3/3"), Contains("film::shard::parse(): shard '3/3' needs 0 <= i < n"));
  CHECK_THROWS_WITH(film::shard::parse("1/0"), Contains("needs 0 <= i < n"));
  CHECK_THROWS_WITH(film::shard::parse("a/b"), Contains("is not of the form i/n"));
  CHECK_THROWS_WITH(film::shard::parse("1"), Contains("is not of the form i/n"));
  CHECK_THROWS_WITH(film::shard::parse("-1/2"), Contains("is not of the form i/n"));
  CHECK(film::shard{1, 3}.contains(4));
  CHECK_FALSE(film::shard{1, 3}.contains(5));
}

TEST_CASE("runner: 1 and 3 threads give identical results, files and reports", "[eval][runner]") {
  const std::uint64_t seed = film::testing::test_seed(77);
  INFO("seed " << seed);
  const scratch_dir scratch("threads");
  const auto& dir = scratch.path;
  const std::size_t n = 40;
  film::runner_options o1;
  o1.seed = seed;
  o1.threads = 1;
  o1.output = dir / "one" / "episodes.jsonl";  // the folder is created
  auto o3 = o1;
  o3.threads = 3;
  o3.output = dir / "three" / "episodes.jsonl";
  const auto r1 = film::run_episodes(n, fake_episode, o1);
  const auto r3 = film::run_episodes(n, fake_episode, o3);
  REQUIRE(r1.results.size() == n);
  CHECK(r1.ran == n);
  CHECK(r3.ran == n);
  CHECK(r1.results == r3.results);
  for (std::size_t k = 0; k < n; ++k) {
    CHECK(r1.results[k].index == k);
    CHECK(r1.results[k].seed == film::derive_seed(seed, k));
  }
  CHECK(film::make_report(film::summarize(r1.results)) == film::make_report(film::summarize(r3.results)));
  auto l1 = read_lines(o1.output);
  auto l3 = read_lines(o3.output);
  CHECK(l1.size() == n);
  std::sort(l1.begin(), l1.end());
  std::sort(l3.begin(), l3.end());
  CHECK(l1 == l3);
  // threads = 0 (hardware concurrency) and no output file: the same results.
  film::runner_options o0;
  o0.seed = seed;
  o0.threads = 0;
  CHECK(film::run_episodes(n, fake_episode, o0).results == r1.results);
  // Another seed gives other results.
  o0.seed = seed + 1;
  CHECK(film::run_episodes(n, fake_episode, o0).results != r1.results);
}

TEST_CASE("runner: resume after a partial file with a truncated last line", "[eval][runner]") {
  const std::uint64_t seed = film::testing::test_seed(5);
  INFO("seed " << seed);
  const std::size_t n = 12;
  film::runner_options o;
  o.seed = seed;
  o.threads = 2;
  const auto ref = film::run_episodes(n, fake_episode, o);  // in memory only
  const scratch_dir scratch("resume");
  o.output = scratch.path / "episodes.jsonl";
  // Episodes 7, 0, 5, 2 finished (in that order), and episode 9 was being written when the run died.
  const std::string l9 = line_of(ref.results[9]);
  write_text(o.output, line_of(ref.results[7]) + "\n" + line_of(ref.results[0]) + "\n" + line_of(ref.results[5]) +
                           "\n" + line_of(ref.results[2]) + "\n" + l9.substr(0, l9.size() - 10));
  recording rec;
  const auto out = film::run_episodes(n, std::ref(rec), o);
  CHECK(out.resumed == 4);
  CHECK(out.ran == n - 4);
  std::sort(rec.ran.begin(), rec.ran.end());
  CHECK(rec.ran == std::vector<std::size_t>{1, 3, 4, 6, 8, 9, 10, 11});
  CHECK(out.results == ref.results);
  const auto file = film::read_episodes_jsonl(o.output);  // no duplicate, nothing truncated
  CHECK(file.episodes.size() == n);
  CHECK_FALSE(file.truncated_tail);
  CHECK_FALSE(file.missing_final_newline);
  // A second restart runs nothing.
  recording again;
  const auto done = film::run_episodes(n, std::ref(again), o);
  CHECK(again.ran.empty());
  CHECK(done.resumed == n);
  CHECK(done.results == ref.results);
  // resume = false starts over.
  o.resume = false;
  recording fresh;
  CHECK(film::run_episodes(n, std::ref(fresh), o).ran == n);
  CHECK(fresh.ran.size() == n);
  CHECK(read_lines(o.output).size() == n);
}

TEST_CASE("runner: resume after a complete last line without its newline", "[eval][runner]") {
  film::runner_options o;
  o.seed = 9;
  const auto ref = film::run_episodes(4, fake_episode, o);
  const scratch_dir scratch("newline");
  o.output = scratch.path / "episodes.jsonl";
  write_text(o.output, line_of(ref.results[1]));
  const auto out = film::run_episodes(4, fake_episode, o);
  CHECK(out.resumed == 1);
  CHECK(out.results == ref.results);
  CHECK(read_lines(o.output).size() == 4);
  CHECK(film::read_episodes_jsonl(o.output).episodes.size() == 4);
}

TEST_CASE("runner: resume refuses episodes of another seed, shard or suite", "[eval][runner]") {
  film::runner_options o;
  o.seed = 1;
  const auto ref = film::run_episodes(6, fake_episode, o);
  const scratch_dir scratch("mismatch");
  o.output = scratch.path / "episodes.jsonl";
  write_text(o.output, line_of(ref.results[0]) + "\n" + line_of(ref.results[3]) + "\n");
  auto other_seed = o;
  other_seed.seed = 2;
  CHECK_THROWS_WITH(film::run_episodes(6, fake_episode, other_seed),
                    Contains(o.output.string() + ":1: episode 0 was run with seed"));
  auto other_shard = o;
  other_shard.part = {0, 3};
  other_shard.output = o.output.parent_path() / "copy.jsonl";
  std::filesystem::copy_file(o.output, other_shard.output);
  CHECK(film::run_episodes(6, fake_episode, other_shard).resumed == 2);  // 0 and 3 are both in shard 0/3
  other_shard.output = o.output;
  other_shard.part = {1, 3};
  CHECK_THROWS_WITH(film::run_episodes(6, fake_episode, other_shard),
                    Contains(":1: episode 0 belongs to shard 0/3, not to this run's shard 1/3"));
  CHECK_THROWS_WITH(film::run_episodes(3, fake_episode, o), Contains(":2: episode 3 is outside the suite of 3 episodes"));
}

TEST_CASE("runner: malformed lines in episodes.jsonl name the file and the line", "[eval][runner]") {
  film::runner_options o;
  o.seed = 3;
  const auto ref = film::run_episodes(5, fake_episode, o);
  const scratch_dir scratch("malformed");
  o.output = scratch.path / "episodes.jsonl";
  write_text(o.output, line_of(ref.results[0]) + "\n" + "not json at all\n" + line_of(ref.results[1]) + "\n");
  CHECK_THROWS_WITH(film::run_episodes(5, fake_episode, o), Contains("film::read_episodes_jsonl(): " + o.output.string() + ":2:"));
  auto j = film::to_json(ref.results[2]);
  j.erase("total");
  write_text(o.output, line_of(ref.results[0]) + "\n" + j.dump() + "\n");
  CHECK_THROWS_WITH(film::run_episodes(5, fake_episode, o),
                    Contains(o.output.string() + ":2:") && Contains("missing field 'total'"));
  CHECK(read_lines(o.output).size() == 2);  // the file is left as it was
}

TEST_CASE("runner: shards cover every episode exactly once", "[eval][runner]") {
  const std::uint64_t seed = film::testing::test_seed(11);
  INFO("seed " << seed);
  const std::size_t n = 20;
  film::runner_options o;
  o.seed = seed;
  o.threads = 2;
  const auto ref = film::run_episodes(n, fake_episode, o);
  const scratch_dir scratch("shards");
  const auto& dir = scratch.path;
  std::vector<episode_result> merged;
  std::multiset<std::size_t> seen;
  for (std::size_t i = 0; i < 3; ++i) {
    auto os = o;
    os.part = {i, 3};
    os.output = dir / ("shard" + std::to_string(i) + ".jsonl");
    const auto out = film::run_episodes(n, fake_episode, os);
    for (const auto& r : out.results) {
      CHECK(r.index % 3 == i);
      CHECK(r == ref.results[r.index]);
      seen.insert(r.index);
    }
    for (auto& r : film::read_episodes_jsonl(os.output).episodes) merged.push_back(std::move(r));
  }
  CHECK(seen.size() == n);
  for (std::size_t k = 0; k < n; ++k) CHECK(seen.count(k) == 1);
  std::sort(merged.begin(), merged.end(), [](const auto& a, const auto& b) { return a.index < b.index; });
  CHECK(merged == ref.results);
  // More shards than episodes: some shards are empty.
  auto oe = o;
  oe.part = {7, 9};
  CHECK(film::run_episodes(5, fake_episode, oe).results.empty());
}

TEST_CASE("runner: an exception of the episode function propagates, finished episodes stay", "[eval][runner]") {
  film::runner_options o;
  o.seed = 4;
  const scratch_dir scratch("throw");
  o.output = scratch.path / "episodes.jsonl";
  const auto failing = [](const episode_context& ctx) -> episode_result {
    if (ctx.index == 6) throw std::logic_error("backend exploded in episode 6");
    return fake_episode(ctx);
  };
  CHECK_THROWS_WITH(film::run_episodes(10, failing, o), "backend exploded in episode 6");
  CHECK(film::read_episodes_jsonl(o.output).episodes.size() == 6);  // one thread: 0–5 finished
  const auto out = film::run_episodes(10, fake_episode, o);
  CHECK(out.resumed == 6);
  CHECK(out.ran == 4);
  // With several threads, the exception still propagates.
  o.threads = 3;
  o.resume = false;
  CHECK_THROWS_AS(film::run_episodes(10, failing, o), std::logic_error);
  // A result breaking the invariants is rejected.
  const auto invalid = [](const episode_context&) {
    episode_result r;
    r.satisfied = 1;
    r.total = 1;  // success left false
    return r;
  };
  CHECK_THROWS_AS(film::run_episodes(2, invalid, film::runner_options{}), std::invalid_argument);
}

TEST_CASE("runner: invalid UTF-8 in details is replaced, the line stays readable", "[eval][runner]") {
  const scratch_dir scratch("utf8");
  film::runner_options o;
  o.output = scratch.path / "episodes.jsonl";
  const auto fn = [](const episode_context& ctx) {
    auto r = fake_episode(ctx);
    r.details = "error text \xff\xfe from a simulator";
    return r;
  };
  const auto out = film::run_episodes(2, fn, o);
  CHECK(out.ran == 2);
  const auto back = film::read_episodes_jsonl(o.output);
  REQUIRE(back.episodes.size() == 2);
  CHECK_THAT(back.episodes[0].details, Contains("error text") && Contains("from a simulator"));
  std::vector<episode_result> sorted = back.episodes;
  std::sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) { return a.index < b.index; });
  CHECK(sorted == out.results);  // what is returned is what a resumed run reads back
}

TEST_CASE("runner: the progress bar is drawn only on the stream passed", "[eval][runner]") {
  CHECK(film::format_duration(42.4) == "42s");
  CHECK(film::format_duration(187) == "3m07s");
  CHECK(film::format_duration(7500) == "2h05m");
  CHECK(film::format_duration(-1) == "?");
  CHECK(film::format_progress(12, 24, 12, 24.0, 8) == "[####----] 12/24 episodes  0.50 ep/s  ETA 24s");
  CHECK(film::format_progress(12, 24, 0, 3.0, 8) == "[####----] 12/24 episodes  -- ep/s  ETA ?");
  CHECK(film::format_progress(5, 5, 5, 2.0, 4) == "[####] 5/5 episodes  2.50 ep/s  done in 2s");
  std::ostringstream os;
  film::runner_options o;
  o.progress = &os;
  o.progress_redraw = false;
  (void)film::run_episodes(5, fake_episode, o);
  const std::string s = os.str();
  INFO(s);
  CHECK_THAT(s, Contains("0/5 episodes"));
  CHECK_THAT(s, Contains("5/5 episodes"));
  CHECK_THAT(s, Contains("done in"));
  CHECK(s.find('\r') == std::string::npos);
  std::ostringstream tty;
  o.progress = &tty;
  o.progress_redraw = true;
  (void)film::run_episodes(3, fake_episode, o);
  CHECK_THAT(tty.str(), Contains("\r[") && Contains("3/3 episodes"));
  CHECK(tty.str().back() == '\n');
}
