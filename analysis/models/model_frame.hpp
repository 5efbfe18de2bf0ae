// The data a model formula is evaluated on, and the design matrices R would
// build from it: a DataFrame of typed columns (from a CSV table: a column is
// a numeric covariate when every non-missing cell is a number, otherwise a
// factor whose levels are sorted as R's factor() sorts them), and a
// ModelFrame with the response, the fixed-effects design matrix and one
// block per random-effects term.
//
// Coding follows R's model.matrix() with its default contr.treatment:
// a factor in a term is coded by contrasts (level 1 is the reference) when
// the term without it is empty or contained in a preceding term, otherwise
// by indicators for every level; without an intercept the first factor is
// coded by indicators. Columns are named as R names them: "(Intercept)",
// factor + level ("period2", "tempwarm"), covariate names, and ":" between
// the parts of an interaction, the first variable varying fastest. Rows with
// a missing value in any variable the formula uses are dropped (na.omit),
// and levels that no used row has are dropped (drop.unused.levels).
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "analysis/csv.hpp"
#include "analysis/models/formula.hpp"
#include "common/result.hpp"

namespace heritage::analysis::models {

struct DataColumn {
  std::string name;
  bool is_factor = false;
  std::vector<double> values;        // numeric columns; NaN marks a missing cell
  std::vector<std::string> levels;   // factors: sorted as R's factor() sorts them
  std::vector<std::int32_t> codes;   // factors: index into levels, -1 marks a missing cell
};

struct DataFrame {
  std::string source;                // the file (for messages)
  size_t rows = 0;
  std::vector<DataColumn> columns;
  std::vector<std::uint32_t> lines;  // source line of each row (0 when not from a file)
  const DataColumn* find(std::string_view name) const;
};

// Reads the named columns (all when `columns` is empty). Columns listed in
// as_factor are factors even when every cell is a number (R's factor(x) on a
// numeric column: levels in numeric order). Bad input: a column that is not
// in the header.
common::Result<DataFrame> data_frame_from_csv(const CsvTable& table, const std::vector<std::string>& columns,
                                              const std::vector<std::string>& as_factor);

// A design matrix and what each of its columns stands for.
struct DesignMatrix {
  Eigen::MatrixXd X;                 // rows x columns
  std::vector<std::string> names;    // R's coefficient names
  std::vector<int> term_of_column;   // index into terms; -1 for the intercept
  std::vector<Term> terms;           // the terms, in R's order
  bool intercept = false;
  std::vector<std::string> dropped;  // columns left out because they were linear combinations of earlier ones
};

// The grouping factor of a random-effects term (g, or the interaction g1:g2).
struct GroupingFactor {
  std::string label;                 // "g", "g1:g2"
  std::vector<std::uint32_t> codes;  // per model-frame row
  std::vector<std::string> levels;   // sorted; "a:b" for an interaction
};

struct RandomBlock {
  RandomTerm term;
  DesignMatrix effects;              // the columns of the term's left-hand side ("(Intercept)", "Days")
  GroupingFactor group;
};

struct ModelFrame {
  std::string source;
  std::string response;              // "Reaction", or "log(tct_s)"
  Eigen::VectorXd y;
  DesignMatrix fixed;
  std::vector<RandomBlock> random;   // ordered as lme4 orders them: by decreasing number of levels (stable)
  std::vector<size_t> rows;          // the data-frame rows used
  size_t dropped_missing = 0;        // rows left out for a missing value
};

// The design matrix of `terms` over the given rows of the data frame.
// drop_dependent: leave out columns that are linear combinations of earlier
// ones (lme4 does for the fixed effects), naming them in `dropped`.
common::Result<DesignMatrix> design_matrix(const TermList& terms, const DataFrame& data, std::span<const size_t> rows,
                                           bool drop_dependent);

// A grouping variable is always used as a factor (as lme4 does), even when
// its column is numeric. Bad input: a variable that is not a column, a
// factor as the response, log of a value <= 0 (naming the line), or no rows
// left.
common::Result<ModelFrame> build_model_frame(const Formula& formula, const DataFrame& data);

}  // namespace heritage::analysis::models
