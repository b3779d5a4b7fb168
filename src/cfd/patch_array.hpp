// PatchArray: one field's values on one patch of the fluid grid, ghosts included, by global index.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

namespace pstac::cfd {

// Where a field lives: on the faces normal to x, y or z (velocity components), or at centres.
enum class Loc { FaceX = 0, FaceY = 1, FaceZ = 2, Centre = 3 };

inline int face_axis(Loc loc) {
  return loc == Loc::Centre ? -1 : static_cast<int>(loc);
}

// Storage of the index box [first, first + extent) per axis, x fastest. Stencils address it
// with the grid's global indices, so that neighbour and coordinate look-ups need no offsets.
class PatchArray {
public:
  PatchArray() = default;
  PatchArray(const std::array<int, 3>& first, const std::array<int, 3>& extent)
      : first_(first), ext_(extent),
        v_(static_cast<std::size_t>(extent[0]) * extent[1] * extent[2], 0.0) {}

  std::size_t offset(int i, int j, int k) const {
    return static_cast<std::size_t>(i - first_[0]) +
           static_cast<std::size_t>(ext_[0]) *
               (static_cast<std::size_t>(j - first_[1]) +
                static_cast<std::size_t>(ext_[1]) * static_cast<std::size_t>(k - first_[2]));
  }
  double& operator()(int i, int j, int k) { return v_[offset(i, j, k)]; }
  double operator()(int i, int j, int k) const { return v_[offset(i, j, k)]; }
  double& at(const std::array<int, 3>& x) { return v_[offset(x[0], x[1], x[2])]; }
  double at(const std::array<int, 3>& x) const { return v_[offset(x[0], x[1], x[2])]; }
  double& at_offset(std::size_t o) { return v_[o]; }
  double at_offset(std::size_t o) const { return v_[o]; }

  int first(int a) const { return first_[a]; }
  int extent(int a) const { return ext_[a]; }
  int last(int a) const { return first_[a] + ext_[a]; } // one past the end
  std::vector<double>& values() { return v_; }
  const std::vector<double>& values() const { return v_; }

private:
  std::array<int, 3> first_{0, 0, 0};
  std::array<int, 3> ext_{0, 0, 0};
  std::vector<double> v_;
};

} // namespace pstac::cfd
