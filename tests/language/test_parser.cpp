// The statistical instruction parser: normalisation, model file round trip and errors, determinism of
// training, the joint decoder against a brute-force reference, robustness to unusual text, the goal +
// steps parse (empty steps = goal only, the step model's file round trip), and the accuracy on ALFRED
// valid_seen, goal only and with steps (trained on train only; thresholds a few points under the
// measured figures, docs/language.md).
#include <film/language/parser.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <film/concepts/instruction_parser.hpp>
#include <film/language/alfred_annotations.hpp>
#include <film/language/evaluation.hpp>

#include "model_path.hpp"
#include "reference_decoder.hpp"
#include "support/data.hpp"
#include "support/film_catch.hpp"

static_assert(film::InstructionParser<film::statistical_parser>);

namespace {

const film::statistical_parser& shipped() {
  static const film::statistical_parser p = film::statistical_parser::load(film::testing::default_parser_model());
  return p;
}

std::vector<film::labelled_goal> small_training_set() {
  using film::alfred_class;
  using film::task_type;
  std::vector<film::labelled_goal> d;
  const auto add = [&](const char* text, task_type t, const char* o, const char* p, const char* m = nullptr,
                       const char* tg = nullptr, bool sliced = false) {
    film::parsed_instruction g;
    g.type = t;
    g.object_target = alfred_class(o);
    g.parent_target = p ? alfred_class(p) : film::no_class;
    g.mrecep_target = m ? alfred_class(m) : film::no_class;
    g.toggle_target = tg ? alfred_class(tg) : film::no_class;
    g.object_sliced = sliced;
    d.push_back({text, g, "synthetic"});
  };
  for (int i = 0; i < 4; ++i) {
    add("put an apple in the fridge", task_type::pick_and_place_simple, "Apple", "Fridge");
    add("place the apple on the counter", task_type::pick_and_place_simple, "Apple", "CounterTop");
    add("put a chilled apple on the counter", task_type::pick_cool_then_place_in_recep, "Apple", "CounterTop");
    add("put a heated mug in the cabinet", task_type::pick_heat_then_place_in_recep, "Mug", "Cabinet");
    add("rinse the mug and put it on the counter", task_type::pick_clean_then_place_in_recep, "Mug", "CounterTop");
    add("look at the book under the lamp", task_type::look_at_obj_in_light, "Book", nullptr, nullptr, "DeskLamp");
    add("put two books on the desk", task_type::pick_two_obj_and_place, "Book", "Desk");
    add("put a pan with an apple slice on the table", task_type::pick_and_place_with_movable_recep, "Apple",
        "DiningTable", "Pan", nullptr, true);
  }
  return d;
}

// A synthetic set whose goals do not name the receptacle ("put the apple away", three different
// receptacles) while the steps do.
std::vector<film::labelled_goal> goals_with_steps() {
  std::vector<film::labelled_goal> d;
  const char* receptacles[][2] = {{"Fridge", "fridge"}, {"CounterTop", "counter"}, {"DiningTable", "table"}};
  const char* objects[][2] = {{"Apple", "apple"}, {"Tomato", "tomato"}};
  for (int i = 0; i < 4; ++i)
    for (const auto& o : objects)
      for (const auto& r : receptacles) {
        film::parsed_instruction g;
        g.type = film::task_type::pick_and_place_simple;
        g.object_target = film::alfred_class(o[0]);
        g.parent_target = film::alfred_class(r[0]);
        film::labelled_goal x{std::string("put the ") + o[1] + " away", g, "synthetic"};
        x.steps = {std::string("walk to the table"), std::string("pick up the ") + o[1],
                   std::string("turn around and go to the ") + r[1], std::string("put the ") + o[1] + " in the " + r[1]};
        d.push_back(std::move(x));
      }
  return d;
}

// A random sentence of fewer than `max_words` words from a small ALFRED-like vocabulary.
std::string random_sentence(std::mt19937& gen, unsigned max_words) {
  static const std::vector<std::string> words{"put", "a", "the", "apple", "in", "on", "fridge", "counter", "chilled",
                                              "heated", "slice", "knife", "mug", "with", "lamp", "two", "table", "wash",
                                              "pan", "book", "xyzzy", "and", "desk", "cd", "bowl"};
  std::string s;
  const auto len = static_cast<unsigned>(gen() % max_words);
  for (unsigned i = 0; i < len; ++i) s += words[gen() % words.size()] + " ";
  return s;
}

// Reports an evaluation and checks it against minimum accuracies {type, object, parent, mrecep,
// sliced, all five fields}; no parse may be invalid.
void check_accuracy(const char* what, const film::parser_evaluation& ev, const std::array<double, 6>& min) {
  using F = film::parser_field;
  WARN(what << ": type " << 100 * ev.accuracy(F::type) << "%, object " << 100 * ev.accuracy(F::object) << "%, parent "
            << 100 * ev.accuracy(F::parent) << "%, mrecep " << 100 * ev.accuracy(F::mrecep) << "%, sliced "
            << 100 * ev.accuracy(F::sliced) << "%, all fields " << 100 * ev.all_fields_accuracy() << "%");
  CHECK(ev.invalid == 0);
  CHECK(ev.accuracy(F::type) >= min[0]);
  CHECK(ev.accuracy(F::object) >= min[1]);
  CHECK(ev.accuracy(F::parent) >= min[2]);
  CHECK(ev.accuracy(F::mrecep) >= min[3]);
  CHECK(ev.accuracy(F::sliced) >= min[4]);
  CHECK(ev.all_fields_accuracy() >= min[5]);
}

// Options for the tiny synthetic set: every feature and lexicon n-gram kept.
film::parser_training_options small_options(int epochs) {
  film::parser_training_options opt;
  opt.min_feature_count = 1;
  opt.min_lexicon_count = 1;
  opt.epochs = epochs;
  return opt;
}

// Number of sentences of `data` parsed exactly as their gold instruction.
std::size_t fitted(const film::statistical_parser& p, const std::vector<film::labelled_goal>& data) {
  film::parser_workspace ws;
  std::size_t right = 0;
  for (const auto& g : data) {
    auto r = p.parse(g.text, ws);
    r.confidence = 1.0;
    right += r == g.gold ? 1 : 0;
  }
  return right;
}

// Number of goals of `data` whose goal + steps parse is valid and exactly their gold instruction.
std::size_t fitted_with_steps(const film::statistical_parser& p, std::span<const film::labelled_goal> data) {
  film::parser_workspace ws;
  std::size_t right = 0;
  for (const auto& g : data) {
    auto r = p.parse(g.text, g.steps, ws);
    CHECK(film::is_valid(r));
    r.confidence = 1.0;
    right += r == g.gold ? 1 : 0;
  }
  return right;
}

}  // namespace

TEST_CASE("parser: FILM's instruction key lower-cases and strips ASCII punctuation", "[language][parser]") {
  CHECK(film::film_instruction_key("Put a washed Apple in the fridge.") == "put a washed apple in the fridge");
  CHECK(film::film_instruction_key("It's the T.V.-stand!  ") == "its the tvstand  ");
  CHECK(film::film_instruction_key("") == "");
  CHECK(film::film_instruction_key("caf\xc3\xa9 ~`{}") == "caf\xc3\xa9 ");
}

TEST_CASE("parser: training is deterministic for a seed and the model file round-trips", "[language][parser]") {
  const auto data = small_training_set();
  film::parser_training_options opt;
  opt.min_feature_count = 1;
  opt.min_lexicon_count = 1;
  opt.epochs = 5;
  const auto a = film::train_parser(data, opt);
  const auto b = film::train_parser(data, opt);
  const std::string text = a.serialize();
  CHECK(text == b.serialize());
  const auto c = film::statistical_parser::deserialize(text, "memory");
  CHECK(c.serialize() == text);
  film::parser_workspace w1, w2;
  for (const auto& g : data) CHECK(a.parse(g.text, w1) == c.parse(g.text, w2));
  CHECK(fitted(a, data) == data.size());  // it learnt the training set
}

TEST_CASE("parser: the tuple prior is the smoothed log frequency of the training tuples", "[language][parser]") {
  const auto data = small_training_set();  // 8 tuples, 4 sentences each
  auto opt = small_options(2);
  opt.tuple_prior_weight = 0.5;
  opt.tuple_prior_smoothing = 0.25;
  const auto p = film::train_parser(data, opt);
  const double v = static_cast<double>(p.valid_tuple_count());
  REQUIRE(v > 8);
  const double total = 32 + 0.25 * v;
  const auto seen = p.tuple_prior_term(data[0].gold);
  REQUIRE(seen.has_value());
  CHECK(p.tuple_count(data[0].gold) == 4);
  CHECK_THAT(*seen, Catch::Matchers::WithinAbs(0.5 * std::log(4.25 / total), 1e-5));
  film::parsed_instruction unseen = data[0].gold;  // simple, Apple, Fridge -> simple, Mug, Fridge
  unseen.object_target = film::alfred_class("Mug");
  REQUIRE(film::is_valid(unseen));
  CHECK(p.tuple_count(unseen) == 0);
  CHECK_THAT(p.tuple_prior_term(unseen).value(), Catch::Matchers::WithinAbs(0.5 * std::log(0.25 / total), 1e-5));
  film::parsed_instruction invalid = data[0].gold;
  invalid.toggle_target = film::alfred_class("DeskLamp");
  CHECK_FALSE(p.tuple_prior_term(invalid).has_value());
  // The counts survive the file; weight 0 switches the prior off.
  const auto q = film::statistical_parser::deserialize(p.serialize(), "memory");
  CHECK(q.tuple_count(data[0].gold) == 4);
  CHECK(q.tuple_prior_term(unseen).value() == p.tuple_prior_term(unseen).value());
  opt.tuple_prior_weight = 0;
  CHECK(film::train_parser(data, opt).tuple_prior_term(data[0].gold).value() == 0.0f);
  opt.tuple_prior_smoothing = 0;
  CHECK_THROWS_AS(film::train_parser(data, opt), std::invalid_argument);
}

TEST_CASE("parser: the joint loss trains a parser that fits the training set", "[language][parser]") {
  const auto data = small_training_set();
  auto opt = small_options(5);
  opt.joint_weight = 1.0;
  const auto a = film::train_parser(data, opt);
  CHECK(a.serialize() == film::train_parser(data, opt).serialize());
  CHECK(fitted(a, data) == data.size());
  opt.type_conjoined = true;
  CHECK_THROWS_AS(film::train_parser(data, opt), std::invalid_argument);
}

TEST_CASE("parser: plural nouns share the features of their singular", "[language][parser]") {
  const auto stem = [](std::string_view w) {
    std::string_view suffix;
    const std::string_view head = film::detail::singular_stem(w, suffix);
    return std::string(head) + std::string(suffix);
  };
  CHECK(stem("cups") == "cup");
  CHECK(stem("knives") == "knife");
  CHECK(stem("shelves") == "shelf");
  CHECK(stem("boxes") == "box");
  CHECK(stem("potatoes") == "potato");
  CHECK(stem("batteries") == "battery");
  CHECK(stem("watches") == "watch");
  CHECK(stem("glass") == "glass");
  CHECK(stem("this") == "this");
  CHECK(stem("bus") == "bus");
  CHECK(stem("cds") == "cds");  // shorter than 4 letters + s: kept
  std::vector<std::string_view> words{"two", "knives", "on", "shelves"}, stems;
  std::string buffer;
  film::detail::stem_words(words, buffer, stems);
  REQUIRE(stems.size() == 4);
  CHECK(stems[0] == "two");
  CHECK(stems[1] == "knife");
  CHECK(stems[3] == "shelf");
}

TEST_CASE("parser: character n-grams equal the reference and survive the model file", "[language][parser]") {
  // Reference: every n-gram of "<word>" for n in [lo, hi], hashed as feature_hash("c", gram).
  const auto reference = [](const std::vector<std::string_view>& words, std::size_t lo, std::size_t hi) {
    std::vector<std::uint64_t> out;
    for (const auto w : words) {
      if (film::detail::is_context_marker(w)) continue;
      std::string padded(1, '<');
      padded.append(w);
      padded.push_back('>');
      for (std::size_t s = 0; s < padded.size(); ++s)
        for (std::size_t n = lo; n <= hi && s + n <= padded.size(); ++n)
          out.push_back(film::detail::feature_hash("c", std::string_view(padded).substr(s, n)));
    }
    return out;
  };
  const std::uint64_t seed = film::testing::test_seed(19);
  INFO("seed " << seed);
  std::mt19937 gen(static_cast<std::uint32_t>(seed));
  std::uniform_int_distribution<int> len(1, 9), letter('a', 'z'), range(1, 5);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<std::string> text(static_cast<std::size_t>(len(gen)));
    for (auto& w : text) {
      const int n = len(gen);
      for (int i = 0; i < n; ++i) w.push_back(static_cast<char>(letter(gen)));
      if (trial % 7 == 0) w = "on";  // context markers get none
    }
    const std::vector<std::string_view> words(text.begin(), text.end());
    const std::size_t lo = static_cast<std::size_t>(range(gen)), hi = lo + static_cast<std::size_t>(range(gen)) - 1;
    std::vector<std::uint64_t> fast;
    film::detail::char_ngram_features(words, lo, hi, fast);
    auto ref = reference(words, lo, hi);
    std::sort(fast.begin(), fast.end());
    std::sort(ref.begin(), ref.end());
    CHECK(fast == ref);
  }
  // A misspelling unseen in training shares the n-grams of the word it misspells.
  auto data = small_training_set();
  for (int i = 0; i < 4; ++i) {
    data.push_back(data[0]);
    data.back().text = "put a ladle in the sink";
    data.back().gold.object_target = film::alfred_class("Ladle");
    data.back().gold.parent_target = film::alfred_class("SinkBasin");
  }
  film::parser_training_options opt;
  opt.min_feature_count = 1;
  opt.min_lexicon_count = 1;
  opt.epochs = 5;
  opt.char_ngram_min = 3;
  opt.char_ngram_max = 5;
  const auto a = film::train_parser(data, opt);
  const std::string text = a.serialize();
  CHECK(text.find("char_ngrams 3 5\n") != std::string::npos);
  const auto c = film::statistical_parser::deserialize(text, "memory");
  CHECK(c.serialize() == text);
  film::parser_workspace ws;
  CHECK(c.parse("put the laddle in the sink", ws).object_target == film::alfred_class("Ladle"));
  // Format 7 with a step model (n-grams in the step model only) and goal-step weights.
  for (auto& g : data) g.steps = {"walk to the counter", g.text};
  film::parser_training_options step_opt = opt;
  step_opt.tuple_prior_weight = 0;
  auto m = film::train_parser(data, [&] {
    auto o = opt;
    o.char_ngram_min = o.char_ngram_max = 0;
    return o;
  }());
  CHECK(m.serialize().rfind("film_statistical_parser 3\n", 0) == 0);
  m.set_step_model(film::train_step_parser(data, step_opt), {1, 1, 1, 1, 1, 1});
  m.set_goal_step_weights(film::goal_step_source::last_step, {0.5, 0, 0.5, 0, 0, 0});
  const std::string text7 = m.serialize();
  CHECK(text7.rfind("film_statistical_parser 7\n", 0) == 0);
  const auto m7 = film::statistical_parser::deserialize(text7, "memory");
  CHECK(m7.serialize() == text7);
  CHECK(m7.goal_step_weights()[0][0] == 0.5f);
  for (const auto& g : data) CHECK(m7.parse(g.text, g.steps, ws) == m.parse(g.text, g.steps, ws));
  opt.char_ngram_min = opt.char_ngram_max = 0;  // off: no n-gram line, as before
  CHECK(film::train_parser(data, opt).serialize().find("char_ngrams") == std::string::npos);
  opt.char_ngram_min = 6;  // min > max
  opt.char_ngram_max = 5;
  CHECK_THROWS_AS(film::train_parser(data, opt), std::invalid_argument);
  std::string bad = text;
  bad.replace(bad.find("char_ngrams 3 5"), 15, "char_ngrams 5 3");
  using Catch::Matchers::Contains;
  CHECK_THROWS_WITH(film::statistical_parser::deserialize(bad, "m.txt"), Contains("m.txt line") && Contains("char_ngrams"));
}

TEST_CASE("parser: malformed model files name the source and the line", "[language][parser]") {
  const auto data = small_training_set();
  film::parser_training_options opt;
  opt.min_feature_count = 1;
  opt.epochs = 1;
  const std::string text = film::train_parser(data, opt).serialize();
  using Catch::Matchers::Contains;
  CHECK_THROWS_WITH(film::statistical_parser::deserialize("", "m.txt"), Contains("m.txt line 1") && Contains("end of file"));
  CHECK_THROWS_WITH(film::statistical_parser::deserialize("film_statistical_parser 9\n", "m.txt"), Contains("header"));
  CHECK_THROWS_WITH(film::statistical_parser::deserialize(text.substr(0, text.size() / 2), "m.txt"), Contains("m.txt line"));
  std::string bad = text;
  bad.replace(bad.find("labels object"), 13, "labels objekt");
  CHECK_THROWS_WITH(film::statistical_parser::deserialize(bad, "m.txt"), Contains("line 3") && Contains("labels object"));
  CHECK_THROWS_WITH(film::statistical_parser::load("/nonexistent/model.txt"), Contains("/nonexistent/model.txt"));
  film::statistical_parser empty;
  CHECK_THROWS_AS(empty.parse("put an apple in the fridge"), std::logic_error);
  CHECK_THROWS_AS(film::train_parser({}), std::invalid_argument);
}

TEST_CASE("parser: joint decoding equals the brute-force reference", "[language][parser]") {
  const auto& p = shipped();
  const std::uint64_t seed = film::testing::test_seed(7);
  INFO("seed " << seed);
  std::mt19937 gen(static_cast<std::uint32_t>(seed));
  {
    film::parser_workspace ws;
    for (int n = 0; n < 12; ++n) {
      const std::string s = random_sentence(gen, 9);
      INFO("sentence '" << s << "'");
      const auto fast = p.parse(s, ws);
      const auto ref = film::testing::reference_decode(p, s);
      CHECK(fast.type == ref.type);
      CHECK(fast.object_target == ref.object_target);
      CHECK(fast.parent_target == ref.parent_target);
      CHECK(fast.mrecep_target == ref.mrecep_target);
      CHECK(fast.toggle_target == ref.toggle_target);
      CHECK(fast.object_sliced == ref.object_sliced);
      CHECK_THAT(fast.confidence, Catch::Matchers::WithinRel(ref.confidence, 1e-3));
    }
  }
}

TEST_CASE("parser: the n best parses are the reference ranking's first n", "[language][parser]") {
  const auto& p = shipped();
  const std::uint64_t seed = film::testing::test_seed(17);
  INFO("seed " << seed);
  std::mt19937 gen(static_cast<std::uint32_t>(seed));
  film::parser_workspace ws, ws1;
  const std::vector<std::string> steps{"walk to the fridge", "take the apple out", "put the apple on the counter"};
  for (int n = 0; n < 8; ++n) {
    const std::string s = random_sentence(gen, 9);
    const std::span<const std::string> st = n % 2 == 0 ? std::span<const std::string>{} : std::span<const std::string>{steps};
    INFO("sentence '" << s << "', " << st.size() << " steps");
    const auto best = p.parse_n_best(s, st, 12, ws);
    const auto ref = film::testing::reference_ranking(p, s, st);
    REQUIRE(best.size() == 12);
    const auto one = p.parse(s, st, ws1);
    CHECK(best.front() == one);
    CHECK(best.front().confidence == one.confidence);
    double total = 0;
    for (std::size_t r = 0; r < best.size(); ++r) {
      INFO("rank " << r);
      CHECK(film::check_instruction(best[r]) == film::instruction_error::ok);
      for (std::size_t q = 0; q < r; ++q) CHECK_FALSE(best[q] == best[r]);
      // Same tuple as the reference at this rank, or one whose score ties it to float rounding.
      const auto it = std::find_if(ref.begin(), ref.end(), [&](const auto& e) {
        auto x = e.x;
        x.confidence = best[r].confidence;
        return x == best[r];
      });
      REQUIRE(it != ref.end());
      CHECK_THAT(it->score, Catch::Matchers::WithinAbs(ref[r].score, 1e-4));
      CHECK_THAT(best[r].confidence, Catch::Matchers::WithinRel(it->x.confidence, 1e-3));
      if (r > 0) CHECK(best[r].confidence <= best[r - 1].confidence);
      total += best[r].confidence;
    }
    CHECK(total <= 1.0 + 1e-9);
  }
  CHECK(p.parse_n_best("put an apple in the fridge", {}, 0, ws).empty());
  CHECK(p.parse_n_best("", {}, 100000, ws).size() == p.valid_tuple_count());
  film::statistical_parser empty;
  CHECK_THROWS_AS(empty.parse_n_best("x", {}, 3, ws), std::logic_error);
}

TEST_CASE("parser: unusual text gets a valid low-confidence parse, never an error", "[language][parser]") {
  auto p = shipped();
  const std::uint64_t seed = film::testing::test_seed(11);
  INFO("seed " << seed);
  std::mt19937 gen(static_cast<std::uint32_t>(seed));
  std::vector<std::string> inputs{"", "   ", "?!.,;", "\xf0\x9f\x8d\x8e \xe3\x83\xaa\xe3\x83\xb3\xe3\x82\xb4", "qwerty zxcvb",
                                  std::string(5000, 'a'), "\xff\xfe\x00\x01"};
  std::string longer;
  for (int i = 0; i < 2000; ++i) longer += "put the apple ";
  inputs.push_back(longer);
  for (int n = 0; n < 20; ++n) {
    std::string s(gen() % 64, ' ');
    for (auto& c : s) c = static_cast<char>(gen() % 256);
    inputs.push_back(s);
  }
  for (const auto& s : inputs) {
    film::parsed_instruction r;
    REQUIRE_NOTHROW(r = p.parse(s));
    CHECK(film::is_valid(r));
    CHECK(r.confidence > 0.0);
    CHECK(r.confidence <= 1.0);
  }
  // No words the model knows: low confidence.
  CHECK(p.parse("").confidence < 0.5);
  CHECK(p.parse("qwerty zxcvb").confidence < 0.5);
  // A clear sentence: the right parse with a higher confidence.
  const auto clear = p.parse("Put a chilled apple on the counter.");
  CHECK(clear.type == film::task_type::pick_cool_then_place_in_recep);
  CHECK(clear.object_target == film::alfred_class("Apple"));
  CHECK(clear.parent_target == film::alfred_class("CounterTop"));
  CHECK(clear.confidence > p.parse("").confidence);
}

TEST_CASE("parser: accuracy on ALFRED valid_seen", "[language][parser][data]") {
  const auto dir = film::testing::alfred_data_dir();
  FILM_REQUIRE_DATA(dir, "ALFRED data (json_2.1.0/valid_seen)");
  const auto goals = film::read_alfred_goals(*dir / "json_2.1.0" / "valid_seen");
  REQUIRE(goals.size() == 820);
  auto p = shipped();
  const auto ev = film::evaluate_parser(p, goals);
  // Measured with the shipped model: type 94.02, object 90.61, parent 91.46, mrecep 96.22, sliced 98.05,
  // all fields 78.54 (docs/language.md). Thresholds about 2 points under.
  check_accuracy("valid_seen", ev, {0.92, 0.88, 0.89, 0.94, 0.96, 0.76});
}

TEST_CASE("parser: empty steps give exactly the goal-only parse", "[language][parser][steps]") {
  const auto& p = shipped();
  REQUIRE(p.has_step_model());
  // The shipped model's goal part alone (format 3): a parser without a step model ignores the steps.
  std::string text = p.serialize();
  text = text.substr(0, text.find("\nsteps ") + 1);
  REQUIRE(text.rfind("film_statistical_parser 5\n", 0) == 0);
  text[24] = '3';
  const auto goal_only = film::statistical_parser::deserialize(text, "goal part");
  REQUIRE_FALSE(goal_only.has_step_model());
  const std::uint64_t seed = film::testing::test_seed(13);
  INFO("seed " << seed);
  std::mt19937 gen(static_cast<std::uint32_t>(seed));
  film::parser_workspace w1, w2, w3;
  const std::vector<std::string> none, steps{"pick up the apple", "put the apple in the fridge"};
  for (int n = 0; n < 200; ++n) {
    const std::string s = random_sentence(gen, 12);
    INFO("sentence '" << s << "'");
    const auto a = p.parse(s, w1);
    const auto b = p.parse(s, none, w2);
    CHECK(a == b);
    CHECK(a.confidence == b.confidence);
    const auto c = goal_only.parse(s, steps, w3);
    CHECK(c == a);
    CHECK(c.confidence == a.confidence);
  }
}

TEST_CASE("parser: the step model reads what the goal does not say, and round-trips", "[language][parser][steps]") {
  const auto data = goals_with_steps();
  const auto opt = small_options(5);
  auto p = film::train_parser(data, opt);
  // The goal names no receptacle: goal-only parses get at most one of the three receptacles right.
  const std::size_t goal_only = fitted(p, data);
  CHECK(goal_only <= data.size() / 3 + 1);
  p.set_step_model(film::train_step_parser(data, opt), {0.5, 1.0, 1.0, 1.0, 1.0, 1.0});
  REQUIRE(p.has_step_model());
  CHECK(fitted_with_steps(p, data) == data.size());
  // Format 4: the goal model, the step weights and the step model.
  const std::string text = p.serialize();
  CHECK(text.rfind("film_statistical_parser 4\n", 0) == 0);
  const auto q = film::statistical_parser::deserialize(text, "memory");
  REQUIRE(q.has_step_model());
  CHECK(q.serialize() == text);
  CHECK(q.step_weights() == p.step_weights());
  film::parser_workspace ws, w2;
  for (const auto& g : data) {
    const auto a = p.parse(g.text, g.steps, ws), b = q.parse(g.text, g.steps, w2);
    CHECK(a == b);
    CHECK(a.confidence == b.confidence);
  }
  CHECK(film::train_step_parser(data, opt).serialize() == film::train_step_parser(data, opt).serialize());
}

TEST_CASE("parser: the goal model reads the last step as a goal, and round-trips", "[language][parser][steps]") {
  // The goals with steps name no receptacle; goals without steps ("put the apple in the fridge")
  // teach the goal model the receptacle words, which the last step uses.
  auto data = goals_with_steps();
  const std::size_t n_with_steps = data.size();
  for (std::size_t i = 0; i < n_with_steps; ++i) {
    film::labelled_goal x{data[i].steps.back(), data[i].gold, "synthetic"};
    data.push_back(std::move(x));
  }
  const auto opt = small_options(5);
  auto p = film::train_parser(data, opt);
  const std::span<const film::labelled_goal> with_steps(data.data(), n_with_steps);
  // A step model that contributes nothing (weights 0): the goal model alone must read the steps.
  p.set_step_model(film::train_step_parser(with_steps, opt), {0, 0, 0, 0, 0, 0});
  const auto right = [&](const film::statistical_parser& m) { return fitted_with_steps(m, with_steps); };
  CHECK(right(p) <= n_with_steps / 3 + 1);
  CHECK(p.goal_step_weights()[0] == std::array<float, film::parser_field_count>{});
  CHECK(p.serialize().rfind("film_statistical_parser 4\n", 0) == 0);  // no goal-step weights: format 4
  p.set_goal_step_weights(film::goal_step_source::last_step, {0, 1, 1, 1, 1, 1});
  CHECK(right(p) == n_with_steps);
  // All steps joined: the scores are the goal's plus w_f × the goal model's scores of the joined text.
  auto q = p;
  q.set_step_rules({.slicing = false, .appliances = false});  // the scores below are the sources' sum alone
  q.set_goal_step_weights(film::goal_step_source::last_step, {0, 0, 0, 0, 0, 0});
  q.set_goal_step_weights(film::goal_step_source::all_steps, {0.5, 1, 2, 0, 0, 0});
  {
    const auto& g = with_steps[0];
    film::parser_workspace w1, w2, w3;
    q.field_log_probabilities(g.text, g.steps, w1);
    q.field_log_probabilities(g.text, w2);
    std::string joined;
    for (const auto& st : g.steps) joined += st + " ";
    q.field_log_probabilities(joined, w3);
    REQUIRE(w1.scores.size() == w2.scores.size());
    const std::size_t n_type = q.labels(film::parser_field::type).size(), n_obj = q.labels(film::parser_field::object).size(),
                      n_par = q.labels(film::parser_field::parent).size();
    const std::array<float, 3> w{0.5f, 1.0f, 2.0f};
    for (std::size_t i = 0; i < w1.scores.size(); ++i) {
      const std::size_t k = i % q.class_count();
      const float wk = k < n_type ? w[0] : k < n_type + n_obj ? w[1] : k < n_type + n_obj + n_par ? w[2] : 0.0f;
      CHECK(w1.scores[i] == Approx(w2.scores[i] + wk * w3.scores[i]).margin(1e-4));
    }
  }
  // Each step alone, max-pooled: the scores are the goal's plus w_f × per label the maximum over the
  // steps of the goal model's scores of that step.
  {
    auto e = q;
    e.set_goal_step_weights(film::goal_step_source::all_steps, {0, 0, 0, 0, 0, 0});
    e.set_goal_step_weights(film::goal_step_source::each_step, {1, 0, 0.5, 0, 0, 0});
    const auto& g = with_steps[1];
    REQUIRE(g.steps.size() >= 2);
    film::parser_workspace w1, w2, w3;
    e.field_log_probabilities(g.text, g.steps, w1);
    e.field_log_probabilities(g.text, w2);
    std::vector<float> pooled;
    for (const auto& st : g.steps) {
      e.field_log_probabilities(st, w3);
      if (pooled.empty()) pooled = w3.scores;
      for (std::size_t i = 0; i < pooled.size(); ++i) pooled[i] = std::max(pooled[i], w3.scores[i]);
    }
    REQUIRE(w1.scores.size() == pooled.size());
    const std::size_t n_type = e.labels(film::parser_field::type).size(), n_obj = e.labels(film::parser_field::object).size(),
                      n_par = e.labels(film::parser_field::parent).size();
    std::size_t pooled_differs = 0;
    for (std::size_t i = 0; i < w1.scores.size(); ++i) {
      const std::size_t k = i % e.class_count();
      const float wk = k < n_type ? 1.0f : k < n_type + n_obj ? 0.0f : k < n_type + n_obj + n_par ? 0.5f : 0.0f;
      CHECK(w1.scores[i] == Approx(w2.scores[i] + wk * pooled[i]).margin(1e-4));
      if (std::abs(pooled[i] - w3.scores[i]) > 1e-3f) ++pooled_differs;
    }
    CHECK(pooled_differs > 0);  // the maximum is not just the last step's scores
    // Format 6: 18 goal-step weights, read back unchanged.
    const std::string text6 = e.serialize();
    CHECK(text6.rfind("film_statistical_parser 6\n", 0) == 0);
    const auto r6 = film::statistical_parser::deserialize(text6, "memory");
    CHECK(r6.serialize() == text6);
    CHECK(r6.goal_step_weights() == e.goal_step_weights());
    std::string bad6 = text6;
    bad6.replace(0, 26, "film_statistical_parser 5\n");
    CHECK_THROWS_WITH(film::statistical_parser::deserialize(bad6, "m.txt"),
                      Catch::Matchers::Contains("m.txt line") && Catch::Matchers::Contains("12 weights"));
  }
  // Format 5: format 4 and the goal-step weights.
  const std::string text = p.serialize();
  CHECK(text.rfind("film_statistical_parser 5\n", 0) == 0);
  const auto r = film::statistical_parser::deserialize(text, "memory");
  CHECK(r.serialize() == text);
  CHECK(r.goal_step_weights() == p.goal_step_weights());
  CHECK(right(r) == n_with_steps);
  using Catch::Matchers::Contains;
  CHECK_THROWS_WITH(p.set_goal_step_weights(film::goal_step_source::all_steps, {0, 0, -2, 0, 0, 0}),
                    Contains("parent") && Contains("-2"));
  std::string bad = text;
  bad.replace(bad.find("\ngoal_steps ") + 1, 11, "goal_steps x");
  CHECK_THROWS_WITH(film::statistical_parser::deserialize(bad, "m.txt"), Contains("m.txt line") && Contains("step weight"));
  CHECK_THROWS_WITH(film::statistical_parser::deserialize(text.substr(0, text.find("\ngoal_steps ") + 1), "m.txt"),
                    Contains("end of file"));
}

TEST_CASE("parser: bad step models, weights and files are rejected", "[language][parser][steps]") {
  const auto data = goals_with_steps();
  const auto opt = small_options(1);
  auto p = film::train_parser(data, opt);
  using Catch::Matchers::Contains;
  CHECK_THROWS_AS(p.set_step_model(film::statistical_parser{}, {1, 1, 1, 1, 1, 1}), std::invalid_argument);
  CHECK_THROWS_WITH(p.set_step_model(film::train_step_parser(data, opt), {1, -1, 1, 1, 1, 1}),
                    Contains("object") && Contains("-1"));
  CHECK_THROWS_WITH(p.set_step_weights({1, 1, 1, 1, 1, std::nan("")}), Contains("sliced"));
  CHECK_FALSE(p.has_step_model());
  auto q = p;
  q.set_step_model(film::train_step_parser(data, opt), {1, 1, 1, 1, 1, 1});
  CHECK_THROWS_AS(p.set_step_model(q, {1, 1, 1, 1, 1, 1}), std::invalid_argument);  // nested step models
  std::vector<film::labelled_goal> no_steps = small_training_set();
  CHECK_THROWS_WITH(film::train_step_parser(no_steps, opt), Contains("steps"));
  std::string text = q.serialize();
  std::string bad = text;
  bad.replace(bad.find("\nsteps 1 ") + 1, 8, "steps x ");
  CHECK_THROWS_WITH(film::statistical_parser::deserialize(bad, "m.txt"), Contains("m.txt line") && Contains("step weight"));
  CHECK_THROWS_WITH(film::statistical_parser::deserialize(text.substr(0, text.find("\nsteps ") + 1), "m.txt"),
                    Contains("end of file"));
}

TEST_CASE("parser: unusual steps get a valid parse, never an error", "[language][parser][steps]") {
  const auto& p = shipped();
  const std::uint64_t seed = film::testing::test_seed(17);
  INFO("seed " << seed);
  std::mt19937 gen(static_cast<std::uint32_t>(seed));
  std::vector<std::vector<std::string>> inputs{{""},
                                               {"", "", ""},
                                               {"   ", "?!.,;"},
                                               {"\xf0\x9f\x8d\x8e \xe3\x83\xaa\xe3\x83\xb3\xe3\x82\xb4", "\xff\xfe"},
                                               {std::string(5000, 'a')},
                                               std::vector<std::string>(300, "put the apple in the fridge")};
  for (int n = 0; n < 20; ++n) {
    std::vector<std::string> steps(gen() % 6);
    for (auto& s : steps) {
      s.assign(gen() % 64, ' ');
      for (auto& c : s) c = static_cast<char>(gen() % 256);
    }
    inputs.push_back(steps);
  }
  film::parser_workspace ws;
  for (const std::string goal : {"", "Put a chilled apple on the counter.", "\xff\xfe qwerty"})
    for (const auto& steps : inputs) {
      film::parsed_instruction r;
      REQUIRE_NOTHROW(r = p.parse(goal, steps, ws));
      CHECK(film::is_valid(r));
      CHECK(r.confidence > 0.0);
      CHECK(r.confidence <= 1.0);
    }
  // Brute-force decoding agrees with the goal + steps parse too.
  const std::vector<std::string> steps{"walk to the fridge", "take the apple out of the fridge", "go to the counter",
                                       "put the apple on the counter"};
  auto fast = p.parse("move the apple", steps, ws);
  auto ref = film::testing::reference_decode(p, "move the apple", steps);
  CHECK_THAT(fast.confidence, Catch::Matchers::WithinRel(ref.confidence, 1e-3));
  fast.confidence = ref.confidence = 1;
  CHECK(fast == ref);
  CHECK(fast.object_target == film::alfred_class("Apple"));
  CHECK(fast.parent_target == film::alfred_class("CounterTop"));
}

TEST_CASE("parser: step cues are whole words of any step", "[language][parser][steps]") {
  using steps_t = std::vector<std::string>;
  const auto cues = [](const steps_t& s) { return film::read_step_cues(s); };
  CHECK(cues({"Go to the counter.", "Cut the apple in front of you into three chunks."}).slicing);
  CHECK(cues({"SLICE the bread, then put the knife down."}).slicing);
  CHECK(cues({"walk to the table", "begin chopping the lettuce"}).slicing);
  CHECK(cues({"Dice the potato."}).slicing);
  CHECK(cues({}) == film::step_cues{});
  CHECK_FALSE(cues({"Pick up the sliced apple.", "Put the slices in the fridge."}).slicing);
  CHECK_FALSE(cues({"Take the shortcut to the cutlery drawer.", "slicer", "uncut"}).slicing);
  CHECK(cues({"Put the apple in the microwave."}) == film::step_cues{.heating = true});
  CHECK(cues({"Open the refrigerator, then close it."}) == film::step_cues{.cooling = true});
  CHECK(cues({"Rinse the mug."}) == film::step_cues{.cleaning = true});
  CHECK(cues({"Heat it", "chill it", "wash it", "cut it"}) ==
        film::step_cues{.slicing = true, .heating = true, .cooling = true, .cleaning = true});
  CHECK(cues({"Walk to the microwaveoven and the sinks-counter."}) == film::step_cues{});  // "microwaveoven", "sinkscounter"
}

TEST_CASE("parser: a slicing word in the steps gives a sliced parse", "[language][parser][steps]") {
  using steps_t = std::vector<std::string>;
  auto p = shipped();
  REQUIRE(p.step_rules() == film::step_rules{.slicing = true, .appliances = true});
  auto off = p;
  off.set_step_rules({.slicing = false, .appliances = true});
  film::parser_workspace ws;
  // Goals that do not say the object is sliced, with steps that say to cut it.
  const std::vector<std::pair<std::string, steps_t>> cases{
      {"Put a clean apple on the table.",
       {"Turn right and go to the dining table.", "Pick up the big knife on the table.", "Go to the right side of the table.",
        "Use the knife to cut the apple.", "Move to the left.", "Put the knife down.", "Move to the right.",
        "Pick up a piece of the apple.", "Go to the sink.", "Rinse the apple in the sink.", "Go back to the table.",
        "Put the apple on the table."}},
      {"Place a cooked apple into a fridge.",
       {"Walk to the table.", "Pick up the knife on the table.", "Go to the counter.", "Slice the apple on the counter.",
        "Step back.", "Put the knife in the cabinet.", "Step forward.", "Pick up a slice of the apple.", "Go to the microwave.",
        "Heat the apple in the microwave.", "Go to the fridge.", "Put the apple in the fridge."}},
      {"Put a potato in a pan on the table.",
       {"Go to the sink.", "Take the butter knife off the counter.", "Cut the potato on the counter.", "Put the knife down.",
        "Pick up a potato slice.", "Go to the stove.", "Put the potato in the pan.", "Pick up the pan.", "Go to the table.",
        "Put the pan on the table."}},
      {"Put a tomato in the sink.",
       {"Go to the counter.", "Take the butter knife.", "Chop the tomato.", "Leave the knife on the counter.",
        "Take a tomato piece.", "Put it in the sink."}}};
  std::size_t unsliced_without_rule = 0;
  for (const auto& [goal, steps] : cases) {
    INFO(goal);
    const auto r = p.parse(goal, steps, ws);
    CHECK(film::is_valid(r));
    CHECK(r.object_sliced);
    CHECK(r.confidence > 0.0);
    CHECK(r.confidence <= 1.0);
    // The brute-force decoder sees the same scores (field_log_probabilities() applies the rule).
    auto ref = film::testing::reference_decode(p, goal, steps);
    CHECK(ref.object_sliced);
    if (!off.parse(goal, steps, ws).object_sliced) ++unsliced_without_rule;
  }
  // Without the rule the goal's evidence wins in some of them (3 of the 4 with the shipped model):
  // the rule is what slices them.
  CHECK(unsliced_without_rule >= 1);
  // Steps without a slicing word: exactly the parse without the rule, scores included.
  const steps_t plain{"Walk to the fridge.", "Take the apple out of the fridge.", "Go to the counter.",
                      "Put the apple on the counter."};
  REQUIRE_FALSE(film::read_step_cues(plain).slicing);
  film::parser_workspace w1, w2;
  p.field_log_probabilities("Put a cold apple on the counter.", plain, w1);
  off.field_log_probabilities("Put a cold apple on the counter.", plain, w2);
  CHECK(w1.scores == w2.scores);
}

TEST_CASE("parser: steps that never name heating, cooling or washing rule out that type", "[language][parser][steps]") {
  using steps_t = std::vector<std::string>;
  auto p = shipped();
  auto off = p;
  off.set_step_rules({.slicing = true, .appliances = false});
  film::parser_workspace ws;
  // Goals whose type word the steps contradict: the steps go to another appliance (or none).
  const std::vector<std::tuple<std::string, steps_t, film::task_type>> cases{
      {"Put a heated apple on the counter.",
       {"Walk to the fridge.", "Take the apple out of the fridge.", "Go to the counter.", "Put the apple on the counter."},
       film::task_type::pick_heat_then_place_in_recep},
      {"Put a chilled mug in the cabinet.",
       {"Go to the coffee maker.", "Pick up the mug.", "Go to the microwave.", "Heat the mug in the microwave.",
        "Go to the cabinet.", "Put the mug in the cabinet."},
       film::task_type::pick_cool_then_place_in_recep},
      {"Put a washed apple on the table.",
       {"Go to the counter.", "Pick up the apple.", "Go to the table.", "Put the apple on the table."},
       film::task_type::pick_clean_then_place_in_recep}};
  std::size_t ruled_type_without_rule = 0;
  for (const auto& [goal, steps, ruled_out] : cases) {
    INFO(goal);
    const auto r = p.parse(goal, steps, ws);
    CHECK(film::is_valid(r));
    CHECK(r.type != ruled_out);
    CHECK(film::testing::reference_decode(p, goal, steps).type != ruled_out);
    if (off.parse(goal, steps, ws).type == ruled_out) ++ruled_type_without_rule;
  }
  // Without the rule the goal's type word wins in some of them: the rule is what changes the type.
  CHECK(ruled_type_without_rule >= 1);
  // Steps that name all three and no slicing: the rules change no score.
  const steps_t all{"Rinse the apple in the sink.", "Heat it in the microwave.", "Chill it in the fridge.",
                    "Put it on the table."};
  auto none = p;
  none.set_step_rules({.slicing = false, .appliances = false});
  film::parser_workspace w1, w2;
  p.field_log_probabilities("Put an apple on the table.", all, w1);
  none.field_log_probabilities("Put an apple on the table.", all, w2);
  CHECK(w1.scores == w2.scores);
  std::vector<float> short_scores(3, 0.0f);
  CHECK_THROWS_WITH(p.apply_step_rules(film::step_cues{}, short_scores),
                    Catch::Matchers::Contains("apply_step_rules(): 3 scores, expected"));
}

TEST_CASE("parser: accuracy with the step instructions on ALFRED valid_seen", "[language][parser][steps][data]") {
  const auto dir = film::testing::alfred_data_dir();
  FILM_REQUIRE_DATA(dir, "ALFRED data (json_2.1.0/valid_seen)");
  const auto goals = film::read_alfred_goals(*dir / "json_2.1.0" / "valid_seen");
  REQUIRE(goals.size() == 820);
  for (const auto& g : goals) REQUIRE_FALSE(g.steps.empty());
  const auto& p = shipped();
  REQUIRE(p.has_step_model());
  const auto ev = film::evaluate_parser_with_steps(p, goals);
  // Measured with the shipped model: type 98.17, object 93.29, parent 93.66, mrecep 97.07, sliced 99.63,
  // all fields 85.00 (docs/language.md; without the step rules type 98.05, sliced 98.78, all fields
  // 84.27). Thresholds about 2 points under.
  check_accuracy("valid_seen goal + steps", ev, {0.96, 0.91, 0.915, 0.95, 0.975, 0.83});
}

namespace {
// Readings given per goal text (most probable first), for evaluate_n_best().
struct scripted_ranker {
  std::vector<std::pair<std::string, std::vector<film::parsed_instruction>>> table;
  std::size_t with_steps_calls = 0;
  const std::vector<film::parsed_instruction>& readings(std::string_view text) const {
    for (const auto& [t, r] : table)
      if (t == text) return r;
    FAIL("no readings for '" << text << "'");
    return table.front().second;
  }
  film::parsed_instruction parse(std::string_view text) { return readings(text).front(); }
  std::vector<film::parsed_instruction> parse_n_best(std::string_view text, std::span<const std::string> steps,
                                                     std::size_t k) {
    with_steps_calls += steps.empty() ? 0 : 1;
    const auto& r = readings(text);
    return {r.begin(), r.begin() + static_cast<std::ptrdiff_t>(std::min(k, r.size()))};
  }
};
film::parsed_instruction simple(const char* object, const char* parent) {
  film::parsed_instruction p;
  p.type = film::task_type::pick_and_place_simple;
  p.object_target = film::alfred_class(object);
  p.parent_target = film::alfred_class(parent);
  return p;
}
}  // namespace

TEST_CASE("parser evaluation: evaluate_n_best counts where the gold tuple is among the readings", "[language][parser]") {
  const auto apple = simple("Apple", "CounterTop"), egg = simple("Egg", "CounterTop"), mug = simple("Mug", "Shelf");
  film::parsed_instruction apple_toggle = apple;  // the toggle is not one of FILM's five fields
  apple_toggle.toggle_target = film::alfred_class("DeskLamp");
  scripted_ranker r{{{"a", {apple_toggle, egg}}, {"b", {egg, mug, apple}}, {"c", {egg, mug}}}, 0};
  const std::vector<film::labelled_goal> goals{{"a", apple, "t", {}}, {"b", apple, "t", {"step"}}, {"c", apple, "t", {}}};
  const film::n_best_evaluation ev = film::evaluate_n_best(r, goals, 3, false);
  CHECK(ev.sentences == 3);
  CHECK(ev.gold_at == std::vector<std::size_t>{1, 0, 1});  // a: first; b: third; c: not among them
  CHECK(ev.recall(1) == Approx(1.0 / 3));
  CHECK(ev.recall(2) == Approx(1.0 / 3));
  CHECK(ev.recall(3) == Approx(2.0 / 3));
  CHECK(ev.recall(7) == Approx(2.0 / 3));
  CHECK(r.with_steps_calls == 0);
  CHECK(film::evaluate_n_best(r, goals, 2, false).recall(2) == Approx(1.0 / 3));  // b's gold is third
  (void)film::evaluate_n_best(r, goals, 1, true);
  CHECK(r.with_steps_calls == 1);  // only b has steps
  CHECK_THROWS_WITH(film::evaluate_n_best(r, goals, 0, false), Catch::Matchers::Contains("k must be > 0"));
  // On the shipped parser the first reading is the parse: recall(1) is the all-fields accuracy.
  auto p = shipped();
  const std::vector<film::labelled_goal> real{{"Put a chilled apple on the counter.", [] {
                                                 film::parsed_instruction g = simple("Apple", "CounterTop");
                                                 g.type = film::task_type::pick_cool_then_place_in_recep;
                                                 return g;
                                               }(), "t", {}},
                                              {"Put a clean spoon on the table.", simple("Spoon", "DiningTable"), "t", {}},
                                              {"rinse the mug", simple("Mug", "CoffeeMachine"), "t", {}}};
  const auto first = film::evaluate_parser(p, real);
  const auto nb = film::evaluate_n_best(p, real, 5, false);
  CHECK(nb.recall(1) == Approx(first.all_fields_accuracy()));
  CHECK(nb.recall(5) >= nb.recall(1));
}

TEST_CASE("parser: shared_statistical_parser answers as its model, and copies share it", "[language][parser]") {
  static_assert(film::StepAwareInstructionParser<film::shared_statistical_parser>);
  static_assert(film::NBestInstructionParser<film::shared_statistical_parser>);
  const auto model = std::make_shared<const film::statistical_parser>(shipped());
  const film::shared_statistical_parser a{model};
  const film::shared_statistical_parser b = a;
  CHECK(&b.model() == model.get());
  film::parser_workspace ws;
  const std::vector<std::string> steps{"pick up the apple", "put the apple on the counter"};
  for (const char* goal : {"Put a chilled apple on the counter.", "Put the apple away.", ""}) {
    INFO(goal);
    CHECK(a.parse(goal) == model->parse(goal, ws));
    CHECK(b.parse(goal, steps) == model->parse(goal, steps, ws));
    CHECK(a.parse_n_best(goal, steps, 4) == model->parse_n_best(goal, steps, 4, ws));
  }
  CHECK_THROWS_WITH(film::shared_statistical_parser{nullptr}, Catch::Matchers::Contains("model is null"));
  CHECK_THROWS_WITH(film::shared_statistical_parser{std::make_shared<const film::statistical_parser>()},
                    Catch::Matchers::Contains("an empty parser"));
}

TEST_CASE("parser: five_fields_correct() is FILM's measure: type, object, parent, mrecep, sliced; not toggle", "[language]") {
  std::array<bool, film::parser_field_count> ok{};
  ok.fill(true);
  CHECK(film::five_fields_correct(ok));
  ok[static_cast<std::size_t>(film::parser_field::toggle)] = false;
  CHECK(film::five_fields_correct(ok));
  for (const film::parser_field f : {film::parser_field::type, film::parser_field::object, film::parser_field::parent,
                                     film::parser_field::mrecep, film::parser_field::sliced}) {
    ok.fill(true);
    ok[static_cast<std::size_t>(f)] = false;
    INFO(film::to_string(f));
    CHECK_FALSE(film::five_fields_correct(ok));
  }
}
