// The statistical instruction parser: normalisation, model file round trip and errors, determinism of
// training, the joint decoder against a brute-force reference, robustness to unusual text, and the
// accuracy on ALFRED valid_seen (trained on train only; thresholds a few points under the measured
// figures, docs/language.md).
#include <film/language/parser.hpp>

#include <cmath>
#include <cstdint>
#include <random>
#include <string>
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
  const std::vector<std::string> words{"put", "a", "the", "apple", "in", "on", "fridge", "counter", "chilled", "heated",
                                       "slice", "knife", "mug", "with", "lamp", "two", "table", "wash", "pan", "book",
                                       "xyzzy", "and", "desk", "cd", "bowl"};
  {
    film::parser_workspace ws;
    for (int n = 0; n < 12; ++n) {
      std::string s;
      const int len = static_cast<int>(gen() % 9);
      for (int i = 0; i < len; ++i) s += words[gen() % words.size()] + " ";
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
  using F = film::parser_field;
  WARN("valid_seen: type " << 100 * ev.accuracy(F::type) << "%, object " << 100 * ev.accuracy(F::object)
                           << "%, parent " << 100 * ev.accuracy(F::parent) << "%, mrecep " << 100 * ev.accuracy(F::mrecep)
                           << "%, sliced " << 100 * ev.accuracy(F::sliced) << "%, all fields "
                           << 100 * ev.all_fields_accuracy() << "%");
  CHECK(ev.invalid == 0);
  // Measured with the shipped model: type 94.02, object 90.61, parent 91.46, mrecep 96.22, sliced 98.05,
  // all fields 78.54 (docs/language.md). Thresholds about 2 points under.
  CHECK(ev.accuracy(F::type) >= 0.92);
  CHECK(ev.accuracy(F::object) >= 0.88);
  CHECK(ev.accuracy(F::parent) >= 0.89);
  CHECK(ev.accuracy(F::mrecep) >= 0.94);
  CHECK(ev.accuracy(F::sliced) >= 0.96);
  CHECK(ev.all_fields_accuracy() >= 0.76);
}
