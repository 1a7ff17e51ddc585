/// @file
/// Type-erased backends for choices made at run time (e.g. `--perception gt|degraded` on a command
/// line): `any_depth_estimator`, `any_segmenter`, `any_instruction_parser`, `any_environment`, and
/// `any_search_policy<N>`. Each holds any model of its concept by value and costs one virtual call per
/// frame (or episode), never per pixel; this is the only place where film uses virtual functions.
/// They model their own concept, so they plug into every film template.
#pragma once

#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include <film/concepts/check.hpp>
#include <film/config.hpp>

FILM_BEGIN_NAMESPACE

namespace detail {
template <class T, class Any>
concept not_self = !std::is_same_v<std::remove_cvref_t<T>, Any>;
}  // namespace detail

/// Any DepthEstimator, chosen at run time. Move-only.
class any_depth_estimator {
 public:
  /// Wraps `backend` (moved or copied in).
  template <class T>
    requires(detail::not_self<T, any_depth_estimator> && DepthEstimator<std::remove_cvref_t<T>>)
  explicit any_depth_estimator(T&& backend)
      : self_(std::make_unique<model<std::remove_cvref_t<T>>>(std::forward<T>(backend))) {}
  /// Forwards to the wrapped backend.
  void estimate_depth(const observation& obs, depth_view out) { self_->estimate_depth(obs, out); }

 private:
  struct concept_t {
    virtual ~concept_t() = default;
    virtual void estimate_depth(const observation&, depth_view) = 0;
  };
  template <class T>
  struct model final : concept_t {
    explicit model(T b) : backend(std::move(b)) {}
    void estimate_depth(const observation& obs, depth_view out) override { backend.estimate_depth(obs, out); }
    T backend;
  };
  std::unique_ptr<concept_t> self_;
};

/// Any Segmenter, chosen at run time. Move-only.
class any_segmenter {
 public:
  /// Wraps `backend` (moved or copied in).
  template <class T>
    requires(detail::not_self<T, any_segmenter> && Segmenter<std::remove_cvref_t<T>>)
  explicit any_segmenter(T&& backend) : self_(std::make_unique<model<std::remove_cvref_t<T>>>(std::forward<T>(backend))) {}
  /// Forwards to the wrapped backend.
  void segment(const observation& obs, segmentation_out out) { self_->segment(obs, out); }

 private:
  struct concept_t {
    virtual ~concept_t() = default;
    virtual void segment(const observation&, segmentation_out) = 0;
  };
  template <class T>
  struct model final : concept_t {
    explicit model(T b) : backend(std::move(b)) {}
    void segment(const observation& obs, segmentation_out out) override { backend.segment(obs, out); }
    T backend;
  };
  std::unique_ptr<concept_t> self_;
};

/// Any InstructionParser, chosen at run time. Move-only.
class any_instruction_parser {
 public:
  /// Wraps `backend` (moved or copied in).
  template <class T>
    requires(detail::not_self<T, any_instruction_parser> && InstructionParser<std::remove_cvref_t<T>>)
  explicit any_instruction_parser(T&& backend)
      : self_(std::make_unique<model<std::remove_cvref_t<T>>>(std::forward<T>(backend))) {}
  /// Forwards to the wrapped backend.
  parsed_instruction parse(std::string_view goal) { return self_->parse(goal); }
  /// Forwards goal and steps to a StepAwareInstructionParser; a goal-only backend ignores `steps`
  /// (film::parse_instruction()).
  parsed_instruction parse(std::string_view goal, std::span<const std::string> steps) { return self_->parse(goal, steps); }
  /// Forwards to an NBestInstructionParser; any other backend gives its one parse (at most `k`,
  /// so none for k = 0).
  std::vector<parsed_instruction> parse_n_best(std::string_view goal, std::span<const std::string> steps, std::size_t k) {
    return self_->parse_n_best(goal, steps, k);
  }

 private:
  struct concept_t {
    virtual ~concept_t() = default;
    virtual parsed_instruction parse(std::string_view) = 0;
    virtual parsed_instruction parse(std::string_view, std::span<const std::string>) = 0;
    virtual std::vector<parsed_instruction> parse_n_best(std::string_view, std::span<const std::string>, std::size_t) = 0;
  };
  template <class T>
  struct model final : concept_t {
    explicit model(T b) : backend(std::move(b)) {}
    parsed_instruction parse(std::string_view goal) override { return backend.parse(goal); }
    parsed_instruction parse(std::string_view goal, std::span<const std::string> steps) override {
      return parse_instruction(backend, goal, steps);
    }
    std::vector<parsed_instruction> parse_n_best(std::string_view goal, std::span<const std::string> steps,
                                                 std::size_t k) override {
      if constexpr (NBestInstructionParser<T>) {
        return backend.parse_n_best(goal, steps, k);
      } else {
        if (k == 0) return {};
        return {parse_instruction(backend, goal, steps)};
      }
    }
    T backend;
  };
  std::unique_ptr<concept_t> self_;
};

/// Any SearchPolicy over an N × N grid, chosen at run time. Move-only.
template <std::size_t N>
class any_search_policy {
 public:
  static constexpr std::size_t grid_size = N;  ///< the coarse grid's side
  /// Wraps `backend` (moved or copied in); its grid size must be N.
  template <class T>
    requires(detail::not_self<T, any_search_policy> && SearchPolicy<std::remove_cvref_t<T>> &&
             std::remove_cvref_t<T>::grid_size == N)
  explicit any_search_policy(T&& backend)
      : self_(std::make_unique<model<std::remove_cvref_t<T>>>(std::forward<T>(backend))) {}
  /// Forwards to the wrapped backend.
  void predict_goal(const search_input& in, goal_grid_view out) { self_->predict_goal(in, out); }

 private:
  struct concept_t {
    virtual ~concept_t() = default;
    virtual void predict_goal(const search_input&, goal_grid_view) = 0;
  };
  template <class T>
  struct model final : concept_t {
    explicit model(T b) : backend(std::move(b)) {}
    void predict_goal(const search_input& in, goal_grid_view out) override { backend.predict_goal(in, out); }
    T backend;
  };
  std::unique_ptr<concept_t> self_;
};

/// Any Environment, chosen at run time. Move-only.
class any_environment {
 public:
  /// Wraps `env` (moved or copied in).
  template <class T>
    requires(detail::not_self<T, any_environment> && Environment<std::remove_cvref_t<T>>)
  explicit any_environment(T&& env) : self_(std::make_unique<model<std::remove_cvref_t<T>>>(std::forward<T>(env))) {}
  /// Forwards to the wrapped environment.
  observation reset() { return self_->reset(); }
  /// Forwards to the wrapped environment.
  step_result step(const action& a) { return self_->step(a); }

 private:
  struct concept_t {
    virtual ~concept_t() = default;
    virtual observation reset() = 0;
    virtual step_result step(const action&) = 0;
  };
  template <class T>
  struct model final : concept_t {
    explicit model(T e) : env(std::move(e)) {}
    observation reset() override { return env.reset(); }
    step_result step(const action& a) override { return env.step(a); }
    T env;
  };
  std::unique_ptr<concept_t> self_;
};

static_assert(DepthEstimator<any_depth_estimator>);
static_assert(Segmenter<any_segmenter>);
static_assert(StepAwareInstructionParser<any_instruction_parser>);
static_assert(SearchPolicy<any_search_policy<8>>);
static_assert(Environment<any_environment>);

FILM_END_NAMESPACE
