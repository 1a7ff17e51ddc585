/// @file
/// Umbrella header of the language component: task templates, the statistical instruction parser
/// and its evaluation (FILM_SPEC §4). The ALFRED annotation reader and FILM's prediction tables,
/// which need nlohmann_json, are included separately: <film/language/alfred_annotations.hpp>,
/// <film/language/film_predictions.hpp>.
#pragma once

#include <film/language/evaluation.hpp>  // IWYU pragma: export
#include <film/language/parser.hpp>      // IWYU pragma: export
#include <film/language/task.hpp>        // IWYU pragma: export
#include <film/language/templates.hpp>   // IWYU pragma: export
