#include "widgets/studio/compare_dialog.h"

#include <algorithm>

#include <QCheckBox>
#include <QDialogButtonBox>
#include <QHeaderView>
#include <QLabel>
#include <QTableWidget>
#include <QVBoxLayout>

namespace locstudio {

CompareDialog::CompareDialog(ParameterTable table, const QString& title, QWidget* parent)
    : QDialog(parent), table_(std::move(table)), view_(new QTableWidget(this)), show_all_(new QCheckBox(this)) {
  setWindowTitle(title);
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(new QLabel(tr("%n of %1 rows differ", nullptr, table_.differing()).arg(table_.rows.size()), this));
  layout->addWidget(view_, 1);
  show_all_->setText(tr("Show all parameters"));
  layout->addWidget(show_all_);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close, this);
  layout->addWidget(buttons);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  connect(show_all_, &QCheckBox::toggled, this, &CompareDialog::fill);
  view_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  view_->verticalHeader()->hide();
  view_->horizontalHeader()->setSectionResizeMode(QHeaderView::Interactive);
  view_->horizontalHeader()->setStretchLastSection(true);
  fill();
  resize(720, 420);
}

void CompareDialog::fill() {
  const bool groups = std::any_of(table_.rows.begin(), table_.rows.end(),
                                  [](const ParameterTable::Row& r) { return !r.group.empty(); });
  QStringList headers{QString(), groups ? tr("pipeline") : QString(), tr("parameter")};
  for (const auto& c : table_.columns) headers << QString::fromStdString(c);
  view_->clear();
  view_->setColumnCount(static_cast<int>(headers.size()));
  view_->setHorizontalHeaderLabels(headers);
  view_->setColumnHidden(1, !groups);
  view_->setRowCount(0);
  for (const auto& row : table_.rows) {
    if (!row.differs && !show_all_->isChecked()) continue;
    const int r = view_->rowCount();
    view_->insertRow(r);
    QStringList cells{row.differs ? QStringLiteral("≠") : QString(), QString::fromStdString(row.group),
                      QString::fromStdString(row.key)};
    for (const auto& v : row.values) cells << (v.empty() ? QStringLiteral("–") : QString::fromStdString(v));
    for (int c = 0; c < cells.size(); ++c) {
      auto* item = new QTableWidgetItem(cells[c]);
      if (row.differs) {
        QFont bold = item->font();
        bold.setBold(true);
        item->setFont(bold);
        item->setBackground(QColor(0xfff3c4));
      }
      view_->setItem(r, c, item);
    }
  }
  view_->resizeColumnsToContents();
}

}  // namespace locstudio
