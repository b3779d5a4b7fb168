// Substrate height maps z(x, y) on a regular grid: rough-surface generation, CSV input, Sq, mesh.
#pragma once

#include "mesh/tri_mesh.hpp"

#include <cstdint>
#include <filesystem>
#include <vector>

namespace pstac::mesh {

// Heights at the nodes (x0 + i dx, y0 + j dy), i < nx, j < ny. The map is periodic across y
// with period ny dy (node ny is node 0 again), so a substrate tiles a periodic strip; along x
// it ends at the last node.
struct HeightMap {
  double x0 = 0.0, y0 = 0.0, dx = 0.0, dy = 0.0;
  int nx = 0, ny = 0;
  std::vector<double> z; // z[j * nx + i]

  double period_y() const { return ny * dy; }
  double x1() const { return x0 + (nx - 1) * dx; }
  double node(int i, int j) const; // j taken modulo ny
  // Bilinear interpolation between the nodes (the surface of height_map_mesh() is that
  // surface only at the nodes and along cell edges); x clamped to [x0, x1], y periodic.
  double at(double x, double y) const;
};

// A Gaussian random surface: normally distributed heights with the RMS roughness `sq`, a
// Gaussian autocorrelation exp(-r² / l²) of correlation length l, and optionally printed tracks
// along x (striations, the spreading direction): a cosine across y of `striation_wavelength`
// (rounded so a whole number fits the period) carrying `striation_fraction` of the variance.
// The field is a sum of Fourier modes with random phases, periodic over [x0, x0 + nx dx) and
// across y, then shifted to mean zero and scaled so that its nodes have exactly Sq = sq.
struct RoughSurfaceSpec {
  double x0 = 0.0, x1 = 0.0; // extent along x (the spreading direction)
  double y0 = 0.0, y1 = 0.0; // one period across y (the domain's periodic width)
  double spacing = 0.0;      // target node spacing (rounded to fit whole cells)
  double sq = 0.0;
  double correlation_length = 0.0;
  double striation_wavelength = 0.0; // 0: no striations
  double striation_fraction = 0.0;
  std::uint64_t seed = 1;
};
HeightMap rough_height_map(const RoughSurfaceSpec& spec);

// A flat map at height z over the same kind of extent (two nodes along x, one across y).
HeightMap flat_height_map(double x0, double x1, double y0, double y1, double z);

// Reads "x, y, z" rows (any order) on a regular grid, as a profilometer exports them; lengths
// in metres times `unit`. Throws InputError naming the file and line for a missing node, an
// irregular grid, fewer than 2 × 2 nodes or a repeated node.
HeightMap read_height_map_csv(const std::filesystem::path& path, double unit = 1.0);

// Root-mean-square deviation of the node heights from their mean (Sq, ISO 25178).
double rms_roughness(const HeightMap& map);
double mean_height(const HeightMap& map);

// A pit cut into the surface between node columns i0 < i1 (a dosing reservoir): its cells are
// left out and vertical walls run from the surface's edge nodes down to `bottom_z`, facing into
// the pit, sharing the edge nodes with the surface.
struct HeightMapPit {
  int i0 = 0, i1 = 0;
  double bottom_z = 0.0;
};

// Two triangles per cell, normals +z; across y the surface continues periodically for
// `y_margin` beyond both ends of the period, so a sphere near the periodic boundary sees the
// surface on the other side of it. With `pit`, the pit's cells are cut out and its walls added.
TriMesh height_map_mesh(const HeightMap& map, double y_margin, const HeightMapPit* pit = nullptr);

} // namespace pstac::mesh
