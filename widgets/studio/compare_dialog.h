#pragma once
// CompareDialog: parameter sets or runs side by side, one row per
// section.key (under its pipeline for sets) with each column's value; rows
// whose values differ are marked (≠, bold, tinted) and, by default, the
// only ones shown ("Show all parameters" lists the rest too).

#include <QDialog>

#include "widgets/studio/run_compare.h"

class QCheckBox;
class QTableWidget;

namespace locstudio {

class CompareDialog : public QDialog {
  Q_OBJECT

 public:
  CompareDialog(ParameterTable table, const QString& title, QWidget* parent = nullptr);
  QTableWidget* table() const { return view_; }
  QCheckBox* showAll() const { return show_all_; }
  const ParameterTable& parameters() const { return table_; }

 private:
  void fill();
  ParameterTable table_;
  QTableWidget* view_;
  QCheckBox* show_all_;
};

}  // namespace locstudio
