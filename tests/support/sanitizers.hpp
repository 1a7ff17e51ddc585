// FILM_TEST_UNDER_ASAN: 1 when this translation unit is built with AddressSanitizer, which owns the
// global operator new/delete (a counting replacement is then reported as a mismatch). g++ defines
// __SANITIZE_ADDRESS__; clang 14 only answers __has_feature(address_sanitizer).
#pragma once

#if defined(__SANITIZE_ADDRESS__)
#define FILM_TEST_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define FILM_TEST_UNDER_ASAN 1
#endif
#endif
#ifndef FILM_TEST_UNDER_ASAN
#define FILM_TEST_UNDER_ASAN 0
#endif
