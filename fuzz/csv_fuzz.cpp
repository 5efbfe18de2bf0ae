// The CSV reader (analysis/csv) and the dataset built from it, as
// `heritage anova --csv` does: arbitrary bytes as the file; the first column
// as the subject, the last as the dependent variable, the second as a
// between factor and the third as a within factor where the header has them,
// read both exactly (decimal) and as plain doubles.
#include <cstddef>
#include <cstdint>
#include <string>

#include "analysis/csv.hpp"
#include "analysis/dataset.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace heritage;
  static const std::string kFile = "fuzz.csv";
  auto table = analysis::parse_csv(fuzz::as_text(data, size), kFile);
  if (!table.ok()) {
    fuzz::expect_bad_input(table.error(), kFile);
    return 0;
  }
  // Every cell is readable, and rows come in source order.
  std::size_t bytes = 0;
  for (std::size_t r = 0; r < table->rows(); ++r) {
    if (r > 0 && table->line(r) <= table->line(r - 1)) fuzz::violated("rows come in source order", std::to_string(r));
    for (std::size_t c = 0; c < table->columns(); ++c) bytes += table->cell(r, c).size();
  }
  if (bytes > size) fuzz::violated("cells hold no more than the file", std::to_string(bytes));

  const auto& header = table->header();
  if (header.size() < 2) return 0;
  for (auto input : {analysis::NumericInput::exact_decimal, analysis::NumericInput::plain_double}) {
    analysis::DatasetSpec spec;
    spec.input = input;
    spec.subject = header.front();
    spec.dv = header.back();
    if (header.size() >= 3) spec.between.push_back(header[1]);
    if (header.size() >= 4) spec.within.push_back(header[2]);
    auto dataset = analysis::dataset_from_csv(*table, spec);
    if (!dataset.ok()) fuzz::expect_bad_input(dataset.error(), kFile);
  }
  return 0;
}
