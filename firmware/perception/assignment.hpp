#pragma once
// Minimum-cost one-to-one assignment of rows to columns (Hungarian method with potentials, shortest
// augmenting paths, O(rows^2 * cols)) on a fixed-capacity matrix: no allocation, sizes known at compile time.

#include <array>
#include <cstddef>
#include <limits>

namespace robogame::perception {

template <std::size_t MaxRows, std::size_t MaxCols>
class AssignmentSolver {
  static_assert(MaxRows <= MaxCols, "every row needs a column: MaxRows <= MaxCols");

 public:
  static constexpr std::size_t kMaxRows = MaxRows;
  static constexpr std::size_t kMaxCols = MaxCols;

  // Sets the problem size and fills every cost with `value`. Returns false (nothing changed) when
  // rows > cols or either exceeds its capacity.
  bool reset(std::size_t rows, std::size_t cols, double value) {
    if (rows > cols || rows > MaxRows || cols > MaxCols) {
      return false;
    }
    rows_ = rows;
    cols_ = cols;
    for (std::size_t r = 0; r < rows; ++r) {
      for (std::size_t c = 0; c < cols; ++c) {
        cost_[r * MaxCols + c] = value;
      }
    }
    return true;
  }
  void set(std::size_t row, std::size_t col, double cost) { cost_[row * MaxCols + col] = cost; }
  double get(std::size_t row, std::size_t col) const { return cost_[row * MaxCols + col]; }

  // Assigns every row a distinct column minimising the total cost. Afterwards column_of(row) gives the
  // column of each row. Returns the total cost; costs must be finite.
  double solve() {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    // 1-based arrays as in the textbook formulation: index 0 is the virtual start column.
    std::array<double, MaxRows + 1> u{};
    std::array<double, MaxCols + 1> v{};
    std::array<std::size_t, MaxCols + 1> row_of_col{};
    std::array<std::size_t, MaxCols + 1> way{};
    std::array<double, MaxCols + 1> min_slack{};
    std::array<bool, MaxCols + 1> used{};
    for (std::size_t i = 1; i <= rows_; ++i) {
      row_of_col[0] = i;
      std::size_t col0 = 0;
      for (std::size_t j = 0; j <= cols_; ++j) {
        min_slack[j] = kInf;
        used[j] = false;
      }
      do {
        used[col0] = true;
        const std::size_t row0 = row_of_col[col0];
        double delta = kInf;
        std::size_t col1 = 0;
        for (std::size_t j = 1; j <= cols_; ++j) {
          if (used[j]) {
            continue;
          }
          const double slack = get(row0 - 1, j - 1) - u[row0] - v[j];
          if (slack < min_slack[j]) {
            min_slack[j] = slack;
            way[j] = col0;
          }
          if (min_slack[j] < delta) {
            delta = min_slack[j];
            col1 = j;
          }
        }
        for (std::size_t j = 0; j <= cols_; ++j) {
          if (used[j]) {
            u[row_of_col[j]] += delta;
            v[j] -= delta;
          } else {
            min_slack[j] -= delta;
          }
        }
        col0 = col1;
      } while (row_of_col[col0] != 0);
      do {
        const std::size_t col1 = way[col0];
        row_of_col[col0] = row_of_col[col1];
        col0 = col1;
      } while (col0 != 0);
    }
    double total = 0.0;
    for (std::size_t j = 1; j <= cols_; ++j) {
      if (row_of_col[j] != 0) {
        column_of_row_[row_of_col[j] - 1] = j - 1;
        total += get(row_of_col[j] - 1, j - 1);
      }
    }
    return total;
  }

  // The column solve() gave to `row`.
  std::size_t column_of(std::size_t row) const { return column_of_row_[row]; }
  std::size_t rows() const { return rows_; }
  std::size_t cols() const { return cols_; }

 private:
  std::size_t rows_ = 0;
  std::size_t cols_ = 0;
  std::array<double, MaxRows * MaxCols> cost_{};
  std::array<std::size_t, MaxRows> column_of_row_{};
};

}  // namespace robogame::perception
