// Basic types shared by the whole core. No Python here.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>

// Forces inlining of the small functions and lambdas called inside vectorised row loops (GCC
// otherwise judges some of them cold and leaves a call in the loop, which stops vectorisation).
#if defined(__GNUC__)
#define EDACSPH_INLINE __attribute__((always_inline))
#else
#define EDACSPH_INLINE
#endif

namespace edacsph {

// A small fixed-size vector; D is a template parameter so 2D code carries no third component.
template <int D>
using Vec = Eigen::Matrix<double, D, 1>;

template <int D>
using Mat = Eigen::Matrix<double, D, D>;

// Particle indices inside neighbour lists: 32 bits halve the memory traffic of the pair loop.
using PIndex = std::int32_t;
// Offsets into neighbour lists and pair counts can exceed 2^31.
using Offset = std::int64_t;

// Column pointers of a D-vector property. Wrapped so that D is never deduced from std::array's
// size_t parameter (a mismatch with int D); D is deduced from the other arguments instead.
template <class T>
struct NonDeduced {
  using type = T;
};
template <int D>
using CCols = typename NonDeduced<std::array<const double*, static_cast<std::size_t>(D)>>::type;
template <int D>
using MCols = typename NonDeduced<std::array<double*, static_cast<std::size_t>(D)>>::type;

// Errors in user input that the bindings turn into Python ValueError.
struct InputError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

constexpr const char* axis_name(int a) { return a == 0 ? "x" : (a == 1 ? "y" : "z"); }

template <int D>
constexpr void check_dim() {
  static_assert(D == 2 || D == 3, "edacsph supports 2D and 3D");
}

}  // namespace edacsph
