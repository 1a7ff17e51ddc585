/// @file
/// Text normalisation and hashed n-gram features of the statistical instruction parser.
// IWYU pragma: private, include <film/language/parser.hpp>
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <film/config.hpp>

FILM_BEGIN_NAMESPACE

namespace detail {

/// True for the characters of Python's `string.punctuation` (the 32 printable ASCII symbols).
[[nodiscard]] constexpr bool is_ascii_punctuation(char c) noexcept {
  return (c >= '!' && c <= '/') || (c >= ':' && c <= '@') || (c >= '[' && c <= '`') || (c >= '{' && c <= '~');
}

/// ASCII whitespace (space, \t, \n, \v, \f, \r).
[[nodiscard]] constexpr bool is_ascii_space(char c) noexcept { return c == ' ' || (c >= '\t' && c <= '\r'); }

/// Splits normalised text at ASCII whitespace into `out` (cleared first); the views point into `text`.
inline void split_words(std::string_view text, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t i = 0;
  const std::size_t n = text.size();
  while (i < n) {
    while (i < n && is_ascii_space(text[i])) ++i;
    const std::size_t start = i;
    while (i < n && !is_ascii_space(text[i])) ++i;
    if (i > start) out.push_back(text.substr(start, i - start));
  }
}

/// 64-bit FNV-1a, continued from `h`.
[[nodiscard]] constexpr std::uint64_t fnv1a(std::string_view s, std::uint64_t h = 14695981039346656037ull) noexcept {
  for (const char c : s) {
    h ^= static_cast<std::uint8_t>(c);
    h *= 1099511628211ull;
  }
  return h;
}

/// Hash of a feature made of a template tag and up to two words (separated by a byte that cannot
/// occur in normalised words).
[[nodiscard]] constexpr std::uint64_t feature_hash(std::string_view tag, std::string_view a,
                                                   std::string_view b = {}) noexcept {
  std::uint64_t h = fnv1a(tag);
  h = fnv1a("\x1f", h);
  h = fnv1a(a, h);
  h = fnv1a("\x1f", h);
  return fnv1a(b, h);
}

/// Words that open a new phrase for the context feature "last marker before this word": locative
/// prepositions, `with`/`from` (movable receptacle, source) and the conjunctions.
[[nodiscard]] constexpr bool is_context_marker(std::string_view w) noexcept {
  constexpr std::string_view markers[] = {"in",   "into",  "on",   "onto",   "inside", "to",     "at",
                                          "under", "with", "from", "near",   "beside", "by",     "atop",
                                          "over",  "below", "next", "within", "out",   "off",    "and",
                                          "then",  "underneath", "containing", "holding", "using", "onto"};
  for (const auto m : markers)
    if (m == w) return true;
  return false;
}

/// Appends the hashed features of a tokenised sentence to `out` (not cleared): a bias, unigrams,
/// bigrams with sentence boundaries, and "last marker word before w" × w. Allocation-free when
/// `out` has capacity for 3·n + 2 entries.
inline void sentence_features(const std::vector<std::string_view>& words, std::vector<std::uint64_t>& out) {
  out.push_back(feature_hash("bias", ""));
  std::string_view prev = "<s>";
  std::string_view marker = "^";
  for (const auto w : words) {
    out.push_back(feature_hash("u", w));
    out.push_back(feature_hash("b", prev, w));
    if (is_context_marker(w)) {
      marker = w;
    } else {
      out.push_back(feature_hash("m", marker, w));
    }
    prev = w;
  }
  out.push_back(feature_hash("b", prev, "</s>"));
}

/// Appends the hashed character n-grams (`min_n` to `max_n` characters, `min_n` ≥ 1) of every word
/// that is not a context marker, the word wrapped in '<' and '>' ("laddle" → "<la", "lad", …,
/// "le>"): shared by misspellings ("laddle", "ladle") and inflections. Each n-gram's hash equals
/// feature_hash("c", gram). Allocation-free when `out` has the capacity.
inline void char_ngram_features(const std::vector<std::string_view>& words, std::size_t min_n, std::size_t max_n,
                                std::vector<std::uint64_t>& out) {
  const std::uint64_t tag = fnv1a("\x1f", fnv1a("c"));
  for (const auto w : words) {
    if (is_context_marker(w)) continue;
    const std::size_t len = w.size() + 2;  // with the two boundary characters
    const auto at = [&](std::size_t i) { return i == 0 ? '<' : i == len - 1 ? '>' : w[i - 1]; };
    for (std::size_t s = 0; s + min_n <= len; ++s) {
      std::uint64_t h = tag;
      for (std::size_t n = 1; n <= max_n && s + n <= len; ++n) {
        h ^= static_cast<std::uint8_t>(at(s + n - 1));
        h *= 1099511628211ull;
        if (n >= min_n) out.push_back(fnv1a("\x1f", h));
      }
    }
  }
}

/// The singular of an English plural noun by suffix rules ("cups" → "cup", "knives" → "knife",
/// "shelves" → "shelf", "boxes" → "box", "potatoes" → "potato", "batteries" → "battery"); other
/// words (shorter than 4 letters, or ending in "ss", "us", "is" or not in "s") are returned as they are.
[[nodiscard]] constexpr std::string_view singular_stem(std::string_view w, std::string_view& suffix) noexcept {
  suffix = {};
  const auto ends = [&](std::string_view s) { return w.size() >= s.size() && w.substr(w.size() - s.size()) == s; };
  if (w.size() < 4 || !ends("s") || ends("ss") || ends("us") || ends("is")) return w;
  if (ends("ies") && w.size() > 4) {
    suffix = "y";
    return w.substr(0, w.size() - 3);
  }
  if (ends("ives")) {
    suffix = "ife";
    return w.substr(0, w.size() - 4);
  }
  if (ends("lves")) {
    suffix = "f";
    return w.substr(0, w.size() - 3);
  }
  if (ends("xes") || ends("ches") || ends("shes") || ends("sses") || ends("oes")) return w.substr(0, w.size() - 2);
  return w.substr(0, w.size() - 1);
}

/// `out` = the singular_stem() of every word; the views point into `buffer` (overwritten).
inline void stem_words(const std::vector<std::string_view>& words, std::string& buffer, std::vector<std::string_view>& out) {
  buffer.clear();
  std::size_t total = 0;
  for (const auto w : words) total += w.size() + 2;
  buffer.reserve(total);  // no reallocation below: the views stay valid
  out.clear();
  for (const auto w : words) {
    std::string_view suffix;
    const std::string_view stem = singular_stem(w, suffix);
    const std::size_t start = buffer.size();
    buffer.append(stem);
    buffer.append(suffix);
    out.emplace_back(buffer.data() + start, buffer.size() - start);
  }
}

/// Appends, for each word whose stem differs from it, the unigram and "last marker" features of
/// the stem (so that "cups" also fires the features of "cup").
inline void stem_features(const std::vector<std::string_view>& words, const std::vector<std::string_view>& stems,
                          std::vector<std::uint64_t>& out) {
  std::string_view marker = "^";
  for (std::size_t i = 0; i < words.size(); ++i) {
    if (is_context_marker(words[i])) {
      marker = words[i];
      continue;
    }
    if (stems[i] == words[i]) continue;
    out.push_back(feature_hash("u", stems[i]));
    out.push_back(feature_hash("m", marker, stems[i]));
  }
}

/// The feature `h` conjoined with task type index `t` (a splitmix64 finaliser of h and t).
[[nodiscard]] constexpr std::uint64_t conjoined_hash(std::uint64_t h, std::size_t t) noexcept {
  std::uint64_t z = h + 0x9E3779B97F4A7C15ull * (static_cast<std::uint64_t>(t) + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/// `out` = the features of `base` conjoined with task type index `t`.
inline void conjoin(const std::vector<std::uint64_t>& base, std::size_t t, std::vector<std::uint64_t>& out) {
  out.clear();
  for (const auto h : base) out.push_back(conjoined_hash(h, t));
}

/// Words with which ALFRED's annotators tell the agent to slice the object in a step ("Cut the
/// apple in front of you into three chunks", "Slice the tomato", also the noun in "pick up the
/// apple slice"; normalised: lower case, no punctuation; not "sliced" or "slices", which the data
/// does not need). In the 2,528 train and 820 valid_seen annotations with steps of
/// `../shared/data/alfred`, every annotation with one of them in a step belongs to a sliced task
/// (299 of 308 sliced annotations have one).
inline constexpr std::array<std::string_view, 8> slicing_words{"slice", "slicing", "cut", "cutting", "chop", "chopping", "dice", "dicing"};

/// Words that name heating or the microwave (normalised). The steps of all 280 heat annotations
/// (train and valid_seen with steps) contain one.
inline constexpr std::array<std::string_view, 18> heating_words{
    "microwave", "microwaves", "microwaved", "microwaving", "stove", "oven",    "heat", "heats", "heated",
    "heating",   "warm",       "warmed",     "warming",     "cook",  "cooked", "cooking", "hot", "nuke"};

/// Words that name cooling or the fridge (normalised, with the annotators' misspellings). The steps
/// of 299 of the 300 cool annotations (train and valid_seen with steps) contain one.
inline constexpr std::array<std::string_view, 18> cooling_words{
    "fridge",        "fridges", "frig",   "frige",   "refrigerator", "refrigerators", "refridgerator", "refrigerate", "refrigerated",
    "refrigerating", "freezer", "cool",   "cooled",  "cooling",      "chill",         "chilled",       "chilling",    "cold"};

/// Words that name washing or the sink (normalised). The steps of all 369 clean annotations (train
/// and valid_seen with steps) contain one.
inline constexpr std::array<std::string_view, 17> cleaning_words{"sink",    "sinks",   "basin",    "faucet", "tap",    "water",
                                                                 "rinse",   "rinsed",  "rinsing",  "wash",   "washed", "washing",
                                                                 "clean",   "cleaned", "cleaning", "tub",    "bathtub"};

/// True when `w` is one of `list`.
template <std::size_t N>
[[nodiscard]] constexpr bool in_word_list(const std::array<std::string_view, N>& list, std::string_view w) noexcept {
  return std::find(list.begin(), list.end(), w) != list.end();
}

}  // namespace detail

/// FILM's instruction key (FILM_SPEC §4.2): the goal sentence lower-cased (ASCII letters) with every
/// ASCII punctuation character removed; spaces (and any non-ASCII bytes) are kept as they are.
/// Example: "Put a washed apple in the fridge." → "put a washed apple in the fridge".
[[nodiscard]] inline std::string film_instruction_key(std::string_view goal) {
  std::string out;
  out.reserve(goal.size());
  for (const char c : goal) {
    if (detail::is_ascii_punctuation(c)) continue;
    out.push_back(c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c);
  }
  return out;
}

FILM_END_NAMESPACE
