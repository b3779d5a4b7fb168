// Back-propagation surrogate of the thesis (table 7.4): one hidden layer of sigmoid units and
// a linear output layer, trained data-parallel over MPI ranks (each rank the gradient sums of
// its blocks of rows, added in one MPI_Allreduce), by gradient descent, Adam or L-BFGS with an
// L2 penalty.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <mpi.h>
#include <string>
#include <vector>

namespace pstac::studies {

// Min-max scaling of each column to [-1, 1] (constant columns map to 0).
struct ColumnScaling {
  Eigen::VectorXd lo, hi;
  static ColumnScaling fit(const Eigen::MatrixXd& rows);
  Eigen::MatrixXd to_unit(const Eigen::MatrixXd& rows) const;
  Eigen::MatrixXd from_unit(const Eigen::MatrixXd& rows) const;
};

class SigmoidNetwork {
public:
  SigmoidNetwork() = default;
  // Weights drawn uniformly in +-sqrt(6 / (fan_in + fan_out)) from std::mt19937_64(seed)'s raw
  // output (the same network on every rank and machine); biases zero.
  SigmoidNetwork(int inputs, int hidden, int outputs, std::uint64_t seed);

  int inputs() const { return static_cast<int>(w1_.cols()); }
  int hidden() const { return static_cast<int>(w1_.rows()); }
  int outputs() const { return static_cast<int>(w2_.rows()); }

  // Rows are samples, in scaled units.
  Eigen::MatrixXd predict(const Eigen::MatrixXd& x) const;
  // Sum over these rows of 0.5 |prediction - target|^2, and its gradient (the same layout as
  // parameters()) added into `grad`. No penalty: the trainer adds it once for all ranks.
  double sum_squared_error(const Eigen::MatrixXd& x, const Eigen::MatrixXd& t,
                           Eigen::VectorXd& grad) const;

  Eigen::VectorXd parameters() const; // w1, b1, w2, b2, column-major
  void set_parameters(const Eigen::VectorXd& p);
  Eigen::VectorXd weight_mask() const; // 1 for weights, 0 for biases (the L2 penalty's)

private:
  Eigen::MatrixXd w1_, w2_; // hidden x inputs, outputs x hidden
  Eigen::VectorXd b1_, b2_;
};

struct TrainSettings {
  std::string optimizer = "adam"; // "adam", "gd" (plain gradient descent, the thesis') or
                                  // "lbfgs" (LBFGS++; epochs bound its iterations)
  double learning_rate = 1e-3;
  double l2 = 1e-4;       // lambda of 0.5 lambda |w|^2 / n, weights only
  long epochs = 5000;     // full-batch steps
  double tolerance = 0.0; // stop when the loss changes by less than this, relative (0: never)
};

struct TrainReport {
  long epochs = 0;   // full-batch loss-and-gradient passes made
  double loss = 0.0; // mean squared error / 2 plus the penalty, scaled units
  double seconds = 0.0;
  double seconds_per_epoch = 0.0;
};

// Trains `net` on the rows (x, t, scaled; the same on every rank). The rows are cut into at
// most 64 fixed blocks; each rank computes the gradient sums of its blocks (block b on rank
// b mod size), the block sums travel in one MPI_Allreduce in which every entry is non-zero on
// one rank only (adding zeros is exact), and every rank adds them in block order: the network
// is the same bit for bit on any number of ranks.
TrainReport train_network(SigmoidNetwork& net, const Eigen::MatrixXd& x, const Eigen::MatrixXd& t,
                          const TrainSettings& s, MPI_Comm comm);

// Normalised RMS error in % of `range` (default: the reference's own range), and Pearson's R,
// of one column.
double nrms_percent(const Eigen::VectorXd& predicted, const Eigen::VectorXd& reference,
                    double range = 0.0);
double pearson_r(const Eigen::VectorXd& a, const Eigen::VectorXd& b);

} // namespace pstac::studies
