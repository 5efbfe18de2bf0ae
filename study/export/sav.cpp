// SPSS .sav output through ReadStat (Debian's libreadstat): numeric columns as
// doubles with system-missing for empty cells, categorical columns coded
// 1..n with value labels, text as strings; every variable carries its label.
#include <readstat.h>

#include <memory>

#include "study/export/export.hpp"

namespace heritage::study {

namespace {

struct WriterFree {
  void operator()(readstat_writer_t* w) const { readstat_writer_free(w); }
};

ssize_t append_bytes(const void* data, size_t len, void* ctx) {
  static_cast<std::string*>(ctx)->append(static_cast<const char*>(data), len);
  return static_cast<ssize_t>(len);
}

common::Error readstat_failure(readstat_error_t e, const std::string& what) {
  return common::failure("sav", what, std::string("ReadStat: ") + readstat_error_message(e));
}

}  // namespace

common::Result<std::string> to_sav(const ExportTable& table, const std::string& file_label) {
  std::unique_ptr<readstat_writer_t, WriterFree> writer(readstat_writer_init());
  CHECK(writer != nullptr);
  readstat_writer_t* w = writer.get();
  std::string bytes;
  if (auto e = readstat_set_data_writer(w, append_bytes); e != READSTAT_OK) return readstat_failure(e, "writer");
  // A fixed file timestamp keeps the bytes a function of the data alone.
  if (auto e = readstat_writer_set_file_timestamp(w, 946684800); e != READSTAT_OK) return readstat_failure(e, "timestamp");
  const std::string label = file_label.substr(0, 64);
  if (auto e = readstat_writer_set_file_label(w, label.c_str()); e != READSTAT_OK) return readstat_failure(e, "file label");

  std::vector<readstat_variable_t*> vars;
  for (size_t c = 0; c < table.columns.size(); ++c) {
    const ExportColumn& col = table.columns[c];
    readstat_variable_t* v = nullptr;
    if (col.type == ExportColumn::Type::text) {
      size_t width = 1;
      for (const auto& row : table.rows)
        if (const auto* s = std::get_if<std::string>(&row[c])) width = std::max(width, s->size());
      v = readstat_add_variable(w, col.name.c_str(), READSTAT_TYPE_STRING, width);
      readstat_variable_set_measure(v, READSTAT_MEASURE_NOMINAL);
    } else {
      v = readstat_add_variable(w, col.name.c_str(), READSTAT_TYPE_DOUBLE, 0);
      if (col.type == ExportColumn::Type::category) {
        readstat_label_set_t* set = readstat_add_label_set(w, READSTAT_TYPE_DOUBLE, ("labels_" + std::to_string(c)).c_str());
        for (size_t k = 0; k < col.categories.size(); ++k)
          readstat_label_double_value(set, static_cast<double>(k + 1), col.categories[k].c_str());
        readstat_variable_set_label_set(v, set);
        readstat_variable_set_measure(v, READSTAT_MEASURE_NOMINAL);
      } else {
        readstat_variable_set_measure(v, READSTAT_MEASURE_SCALE);
      }
    }
    CHECK(v != nullptr);
    readstat_variable_set_label(v, col.label.c_str());
    vars.push_back(v);
  }

  if (auto e = readstat_begin_writing_sav(w, &bytes, static_cast<long>(table.rows.size())); e != READSTAT_OK)
    return readstat_failure(e, "header");
  for (size_t r = 0; r < table.rows.size(); ++r) {
    if (auto e = readstat_begin_row(w); e != READSTAT_OK) return readstat_failure(e, "row " + std::to_string(r + 1));
    for (size_t c = 0; c < table.columns.size(); ++c) {
      const ExportColumn& col = table.columns[c];
      const ExportCell& cell = table.rows[r][c];
      readstat_error_t e = READSTAT_OK;
      if (std::holds_alternative<std::monostate>(cell)) {
        e = col.type == ExportColumn::Type::text ? readstat_insert_string_value(w, vars[c], "")
                                                 : readstat_insert_missing_value(w, vars[c]);
      } else if (const auto* d = std::get_if<double>(&cell)) {
        e = readstat_insert_double_value(w, vars[c], *d);
      } else {
        const std::string& s = std::get<std::string>(cell);
        if (col.type == ExportColumn::Type::category) {
          const auto it = std::find(col.categories.begin(), col.categories.end(), s);
          if (it == col.categories.end())
            return common::failure("sav", col.name, "value '" + s + "' is not one of the column's categories");
          e = readstat_insert_double_value(w, vars[c], static_cast<double>(it - col.categories.begin() + 1));
        } else {
          e = readstat_insert_string_value(w, vars[c], s.c_str());
        }
      }
      if (e != READSTAT_OK) return readstat_failure(e, "row " + std::to_string(r + 1) + ", " + col.name);
    }
    if (auto e = readstat_end_row(w); e != READSTAT_OK) return readstat_failure(e, "row " + std::to_string(r + 1));
  }
  if (auto e = readstat_end_writing(w); e != READSTAT_OK) return readstat_failure(e, "end");
  return bytes;
}

}  // namespace heritage::study
