#include "widgets/studio/parameter_panel.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include <QCheckBox>
#include <QComboBox>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QInputDialog>
#include <QLabel>
#include <QLineEdit>
#include <QMessageBox>
#include <QPainter>
#include <QPushButton>
#include <QScrollArea>
#include <QSpinBox>
#include <QToolButton>
#include <QVBoxLayout>

#include "engine/core/config_io.h"
#include "engine/pipeline/registry.h"
#include "engine/project/pipeline_run.h"
#include "engine/project/project.h"
#include "widgets/studio/compare_dialog.h"

namespace locstudio {

struct ParameterPanel::Pipeline {
  PipelineSpec spec;                           // as the project gives it: name, pipeline type, initial pose
  std::unique_ptr<LocalizerFactory> factory;   // edited values
  std::unique_ptr<LocalizerFactory> defaults;  // never edited
  std::vector<ConfigView> views, default_views;
  std::uint64_t seed = 1;
  QCheckBox* run = nullptr;
  QSpinBox* seed_box = nullptr;
};

struct ParameterPanel::Row {
  Pipeline* pipeline = nullptr;
  std::size_t view = 0;
  const BoundField* field = nullptr;
  std::string default_text;
  QWidget* editor = nullptr;
  QLabel* error = nullptr;
  std::vector<QWidget*> widgets;  // everything shown in the row, for the filter
  QString search_text;
  bool inconsistent = false;  // flagged by the pipeline's cross-field check, not by its own value
};

namespace {

constexpr int kMaxSeed = 2147483647;

// A parameter's name as drawn: without the pipeline's own section (the
// block's header names it: "particles" under "mcl (mcl)", "lidar_odom.x"
// under amcl), elided in the middle when the dock is narrow, so the editor,
// range and reset button stay in view without scrolling sideways. text()
// and the tooltip keep the whole key.
class KeyLabel : public QLabel {
 public:
  KeyLabel(const QString& key, const QString& shown) : QLabel(key), shown_(shown) {}
  QSize sizeHint() const override { return {fontMetrics().horizontalAdvance(shown_) + 2, QLabel::sizeHint().height()}; }
  QSize minimumSizeHint() const override {
    return {fontMetrics().horizontalAdvance(QStringLiteral("upda…min_d")), QLabel::minimumSizeHint().height()};
  }

 protected:
  void paintEvent(QPaintEvent*) override {
    QPainter painter(this);
    painter.setPen(palette().color(foregroundRole()));
    const QRect r = contentsRect();
    painter.drawText(r, Qt::AlignLeft | Qt::AlignVCenter, fontMetrics().elidedText(shown_, Qt::ElideMiddle, r.width()));
  }

 private:
  QString shown_;
};

// `digits` significant digits: the tooltip's range is exact, the column's short.
QString RangeText(const FieldInfo& f, int digits = 6) {
  if (f.has_choices())
    return QString::fromStdString([&] {
      std::string s;
      for (const auto& c : f.choices) s += (s.empty() ? "" : " | ") + c;
      return s;
    }());
  if (f.type == FieldType::kBool || f.type == FieldType::kString) return {};
  auto num = [digits](double v) {
    return std::isinf(v) ? QString(v < 0 ? "-∞" : "∞") : QString::number(v, 'g', digits);
  };
  return "[" + num(f.min) + ", " + num(f.max) + "]";
}

QWidget* MakeEditor(const FieldInfo& info, QObject* context, const std::function<void(const QString&)>& apply) {
  if (info.type == FieldType::kBool) {
    auto* cb = new QCheckBox;
    QObject::connect(cb, &QCheckBox::toggled, context, [apply](bool on) { apply(on ? "true" : "false"); });
    return cb;
  }
  if (info.has_choices()) {  // kChoice (a string member) or kEnum: the same names
    auto* combo = new QComboBox;
    for (const auto& c : info.choices) combo->addItem(QString::fromStdString(c));
    // As narrow as a line edit: a long choice is elided, listed in full when open.
    combo->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
    combo->setMinimumContentsLength(5);
    QObject::connect(combo, &QComboBox::activated, context, [apply, combo](int i) { apply(combo->itemText(i)); });
    return combo;
  }
  auto* edit = new QLineEdit;
  QObject::connect(edit, &QLineEdit::editingFinished, context, [apply, edit] { apply(edit->text()); });
  return edit;
}

}  // namespace

ParameterPanel::ParameterPanel(QWidget* parent)
    : QWidget(parent),
      search_(new QLineEdit(this)),
      sets_box_(new QComboBox(this)),
      seed_(new QSpinBox(this)),
      ticks_(new QWidget(this)),
      ticks_layout_(nullptr),
      scroll_(new QScrollArea(this)) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  auto* top = new QHBoxLayout;
  search_->setPlaceholderText(tr("Search parameters…"));
  search_->setClearButtonEnabled(true);
  // Three short rows (search and set; set actions and seed; re-run
  // ticks), so the panel fits the right dock's default width (400 px).
  top->addWidget(search_, 1);
  top->addWidget(sets_box_, 1);
  layout->addLayout(top);
  auto* actions = new QHBoxLayout;
  auto* save = new QPushButton(tr("Save set…"), this);
  auto* compare = new QPushButton(tr("Compare…"), this);
  auto* reset = new QPushButton(tr("Defaults"), this);
  for (QPushButton* b : {save, compare, reset}) {
    b->setMinimumWidth(b->fontMetrics().horizontalAdvance(b->text()) + 20);  // not the style's 80 px
    actions->addWidget(b);
  }
  actions->addStretch();
  layout->addLayout(actions);
  auto* runs = new QHBoxLayout;
  runs->addWidget(new QLabel(tr("Re-run:"), this));
  ticks_layout_ = new QHBoxLayout(ticks_);
  ticks_layout_->setContentsMargins(0, 0, 0, 0);
  runs->addWidget(ticks_);
  runs->addStretch();
  actions->addWidget(new QLabel(tr("Seed:"), this));
  seed_->setRange(-1, kMaxSeed);
  seed_->setSpecialValueText(tr("mixed"));
  seed_->setValue(1);
  seed_->setToolTip(
      tr("Random seed of every pipeline's runs (the same seed gives the same run); each pipeline's own "
         "seed is beside its name below"));
  seed_->setKeyboardTracking(false);
  connect(seed_, &QSpinBox::valueChanged, this, [this](int v) {
    if (v < 0) return;  // "mixed" is a display state, not a seed
    for (auto& p : pipelines_) setSeedOf(p->spec.name, static_cast<std::uint64_t>(v));
    emit parametersChanged();
  });
  actions->addWidget(seed_);
  layout->addLayout(runs);
  scroll_->setWidgetResizable(true);
  layout->addWidget(scroll_, 1);
  sets_box_->setToolTip(tr("Parameter set: pick one to load it"));
  sets_box_->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
  sets_box_->setMinimumContentsLength(9);  // a set name and the search box both readable at 400 px
  buildBlocks();
  storeSet("default");

  connect(search_, &QLineEdit::textChanged, this, &ParameterPanel::setFilter);
  connect(save, &QPushButton::clicked, this, [this] {
    bool ok = false;
    const QString name = QInputDialog::getText(this, tr("Save parameter set"), tr("Name:"), QLineEdit::Normal,
                                               tr("set %1").arg(sets_.size()), &ok);
    if (!ok || name.trimmed().isEmpty()) return;
    if (!saveSet(name.trimmed())) {
      QMessageBox::warning(this, tr("Save parameter set"),
                           tr("'%1' is a built-in set; choose another name.").arg(name.trimmed()));
    }
  });
  connect(compare, &QPushButton::clicked, this, [this] {
    const QStringList names = setNames();
    bool ok = false;
    const QString first = QInputDialog::getItem(this, tr("Compare parameter sets"), tr("First set:"), names,
                                                std::max(0, static_cast<int>(names.indexOf(current_set_))), false, &ok);
    if (!ok) return;
    const QString other = QInputDialog::getItem(this, tr("Compare parameter sets"), tr("Compare '%1' with:").arg(first),
                                                names, 0, false, &ok);
    if (!ok) return;
    auto* dialog = new CompareDialog(compareTable({first, other}), tr("%1 vs %2").arg(first, other), this);
    dialog->setAttribute(Qt::WA_DeleteOnClose);
    dialog->show();
  });
  connect(reset, &QPushButton::clicked, this, [this] {
    resetAll();
    emit parametersChanged();
  });
  connect(sets_box_, &QComboBox::activated, this, [this](int i) {
    if (loadSet(sets_box_->itemText(i))) emit parametersChanged();
  });
}

ParameterPanel::~ParameterPanel() = default;

QString ParameterPanel::setPipelines(std::shared_ptr<const LocalizerRegistry> registry,
                                     const std::vector<PipelineSpec>& specs) {
  registry_ = std::move(registry);
  pipelines_.clear();
  rows_.clear();
  QStringList problems;
  for (const PipelineSpec& spec : specs) {
    auto f = registry_->MakeFactory(spec.pipeline);
    auto d = registry_->MakeFactory(spec.pipeline);
    if (!f.ok() || !d.ok()) {
      problems << QString::fromStdString(spec.name + ": " + f.status().message());
      continue;
    }
    auto p = std::make_unique<Pipeline>();
    p->spec = spec;
    p->seed = spec.seed;
    p->factory = std::move(*f);
    p->defaults = std::move(*d);
    p->views = p->factory->Parameters();
    p->default_views = p->defaults->Parameters();
    if (Status s = ApplyParameters(spec.params, p->views); !s.ok()) {
      problems << QString::fromStdString(spec.name + ": " + s.message());
    }
    pipelines_.push_back(std::move(p));
  }
  buildBlocks();
  // The built-in sets of this project; the user's come with importSets.
  for (auto it = sets_.begin(); it != sets_.end();) {
    if (const int i = sets_box_->findText(it->first); i >= 0) sets_box_->removeItem(i);
    it = sets_.erase(it);
  }
  ParameterSet defaults;
  defaults.name = "default";
  sets_["default"] = defaults;
  sets_box_->addItem("default");
  storeSet("project");
  setFilter(search_->text());
  return problems.join('\n');
}

void ParameterPanel::buildBlocks() {
  while (QLayoutItem* item = ticks_layout_->takeAt(0)) {
    delete item->widget();
    delete item;
  }
  auto* inner = new QWidget;
  grid_ = new QGridLayout(inner);
  grid_->setVerticalSpacing(2);
  grid_->setColumnStretch(0, 1);
  int r = 0;
  for (auto& p : pipelines_) {
    const QString name = QString::fromStdString(p->spec.name);
    p->run = new QCheckBox(name, ticks_);
    p->run->setChecked(true);
    p->run->setToolTip(
        tr("Re-run %1 (%2) when a parameter or the map changes").arg(name, QString::fromStdString(p->spec.pipeline)));
    connect(p->run, &QCheckBox::toggled, this, &ParameterPanel::parametersChanged);
    ticks_layout_->addWidget(p->run);
    auto* header = new QLabel("<b>" + name.toHtmlEscaped() + "</b> <span style='color:#666'>(" +
                              QString::fromStdString(p->spec.pipeline) + ")</span>");
    p->seed_box = new QSpinBox;
    p->seed_box->setRange(0, kMaxSeed);
    p->seed_box->setValue(static_cast<int>(std::min<std::uint64_t>(p->seed, kMaxSeed)));
    p->seed_box->setKeyboardTracking(false);
    p->seed_box->setToolTip(tr("Random seed of %1's runs").arg(name));
    Pipeline* pp = p.get();
    connect(p->seed_box, &QSpinBox::valueChanged, this, [this, pp](int v) {
      pp->seed = static_cast<std::uint64_t>(v);
      showCommonSeed();
      emit parametersChanged();
    });
    grid_->addWidget(header, r, 0, 1, 2);
    grid_->addWidget(new QLabel(tr("seed")), r, 2);
    grid_->addWidget(p->seed_box, r, 3, 1, 2);
    ++r;
    addRows(*p, &r);
  }
  grid_->setRowStretch(r, 1);
  scroll_->setWidget(inner);  // deletes the previous blocks
  showCommonSeed();
}

void ParameterPanel::addRows(Pipeline& p, int* r) {
  for (std::size_t v = 0; v < p.views.size(); ++v) {
    const ConfigView& view = p.views[v];
    for (const BoundField& f : view.fields()) {
      auto row = std::make_unique<Row>();
      Row* rp = row.get();
      rp->pipeline = &p;
      rp->view = v;
      rp->field = &f;
      const BoundField* df = p.default_views[v].Find(f.info->key);
      rp->default_text = df ? p.default_views[v].GetText(*df) : view.GetText(f);
      const FieldInfo& info = *f.info;
      const QString key = QString::fromStdString(view.section() + "." + info.key);
      const QString range_text = RangeText(info);
      const QString tip = QString::fromStdString(info.description) + "\n" +
                          tr("default: %1").arg(QString::fromStdString(rp->default_text)) +
                          (range_text.isEmpty() ? QString() : "\n" + tr("range: %1").arg(range_text));
      const QString own = QString::fromStdString(p.spec.pipeline) + ".";
      auto* name = new KeyLabel(key, key.startsWith(own) ? key.mid(own.size()) : key);
      name->setToolTip(key + "\n" + tip);
      rp->editor = MakeEditor(info, this, [this, rp](const QString& text) { applyRow(*rp, text); });
      rp->editor->setToolTip(tip);
      rp->editor->setMaximumWidth(100);
      // Units as read ("rad²/rad²", not "rad^2/rad^2"): the column stays narrow.
      auto* unit = new QLabel(QString::fromStdString(info.unit).replace("^2", "²").replace("^3", "³"));
      // A choice's range is its combo box's list (and the tooltip): the
      // column shows numeric ranges only, so it stays narrow.
      auto* range = new QLabel(info.has_choices() ? QString() : RangeText(info, 4));
      range->setStyleSheet("color: #666");
      auto* reset = new QToolButton;
      reset->setText("↺");
      reset->setToolTip(tr("Reset to the default (%1)").arg(QString::fromStdString(rp->default_text)));
      connect(reset, &QToolButton::clicked, this,
              [this, rp] { applyRow(*rp, QString::fromStdString(rp->default_text)); });
      rp->error = new QLabel;
      rp->error->setStyleSheet("color: #c0392b");
      rp->error->setWordWrap(true);
      rp->error->hide();
      grid_->addWidget(name, *r, 0);
      grid_->addWidget(rp->editor, *r, 1);
      grid_->addWidget(unit, *r, 2);
      grid_->addWidget(range, *r, 3);
      grid_->addWidget(reset, *r, 4);
      grid_->addWidget(rp->error, *r + 1, 0, 1, 5);
      *r += 2;
      rp->widgets = {name, rp->editor, unit, range, reset};
      rp->search_text =
          QString::fromStdString(p.spec.name) + "." + key + " " + QString::fromStdString(info.description);
      showRowValue(*rp);
      rows_.push_back(std::move(row));
    }
  }
}

void ParameterPanel::showRowValue(Row& row) {
  const QString text = QString::fromStdString(row.pipeline->views[row.view].GetText(*row.field));
  const QSignalBlocker block(row.editor);
  if (auto* cb = qobject_cast<QCheckBox*>(row.editor))
    cb->setChecked(text == "true");
  else if (auto* combo = qobject_cast<QComboBox*>(row.editor))
    combo->setCurrentText(text);
  else if (auto* edit = qobject_cast<QLineEdit*>(row.editor))
    edit->setText(text);
  const bool changed = text.toStdString() != row.default_text;
  row.widgets.front()->setStyleSheet(changed ? "font-weight: bold" : "");
}

void ParameterPanel::applyRow(Row& row, const QString& text) {
  ConfigView& view = row.pipeline->views[row.view];
  const std::string before = view.GetText(*row.field);
  const Status s = view.SetFromText(row.field->info->key, text.trimmed().toStdString());
  if (!s.ok()) {
    row.error->setText(QString::fromStdString(s.message()) + tr(" — not applied"));
    row.error->show();
    row.editor->setStyleSheet("border: 1px solid #c0392b");
    return;
  }
  row.error->hide();
  row.editor->setStyleSheet("");
  showRowValue(row);
  // A value in range may still break a rule between fields (amcl's
  // min_particles <= max_particles): flagged here on both fields. The value
  // stays applied (the user fixes the other field next) and the re-run goes
  // ahead, so its failure is a row in the runs table as well.
  checkPipeline(*row.pipeline, &row);
  if (view.GetText(*row.field) != before) emit parametersChanged();
}

bool ParameterPanel::checkPipeline(Pipeline& p, Row* edited) {
  for (auto& r : rows_) {
    if (r->pipeline != &p || !r->inconsistent) continue;
    r->inconsistent = false;
    r->error->hide();
    r->editor->setStyleSheet("");
  }
  const Status s = p.factory->Validate();
  if (s.ok()) return true;
  // The message names the field first: "amcl.min_particles: must not exceed ...".
  const std::string& m = s.message();
  const std::string key = m.substr(0, m.find(':'));
  const QString text = QString::fromStdString(m) + tr(" — fix it or the run fails");
  const auto flag = [&](Row& r) {
    r.inconsistent = true;
    r.error->setText(text);
    r.error->show();
    r.editor->setStyleSheet("border: 1px solid #c0392b");
  };
  for (auto& r : rows_) {
    if (r->pipeline == &p && p.views[r->view].section() + "." + r->field->info->key == key) flag(*r);
  }
  if (edited != nullptr) flag(*edited);
  return false;
}

void ParameterPanel::showCommonSeed() {
  const QSignalBlocker block(seed_);
  if (pipelines_.empty()) {
    seed_->setValue(1);
    return;
  }
  const std::uint64_t first = pipelines_.front()->seed;
  const bool common =
      std::all_of(pipelines_.begin(), pipelines_.end(), [&](const auto& p) { return p->seed == first; });
  seed_->setValue(common ? static_cast<int>(std::min<std::uint64_t>(first, kMaxSeed)) : -1);
}

ParameterPanel::Pipeline* ParameterPanel::find(const std::string& name) const {
  for (const auto& p : pipelines_) {
    if (p->spec.name == name) return p.get();
  }
  return nullptr;
}

QString ParameterPanel::setValue(const std::string& name, const std::string& section_key, const std::string& text) {
  for (auto& row : rows_) {
    const ConfigView& view = row->pipeline->views[row->view];
    if (row->pipeline->spec.name != name || view.section() + "." + row->field->info->key != section_key) continue;
    if (auto* edit = qobject_cast<QLineEdit*>(row->editor)) edit->setText(QString::fromStdString(text));
    applyRow(*row, QString::fromStdString(text));
    return row->error->isHidden() ? QString() : row->error->text();
  }
  return tr("%1: no parameter %2").arg(QString::fromStdString(name), QString::fromStdString(section_key));
}

QString ParameterPanel::value(const std::string& name, const std::string& section_key) const {
  for (const auto& row : rows_) {
    const ConfigView& view = row->pipeline->views[row->view];
    if (row->pipeline->spec.name == name && view.section() + "." + row->field->info->key == section_key) {
      return QString::fromStdString(view.GetText(*row->field));
    }
  }
  return {};
}

std::vector<std::string> ParameterPanel::pipelines() const {
  std::vector<std::string> out;
  for (const auto& p : pipelines_) out.push_back(p->spec.name);
  return out;
}

std::vector<std::string> ParameterPanel::selectedPipelines() const {
  std::vector<std::string> out;
  for (const auto& p : pipelines_) {
    if (p->run->isChecked()) out.push_back(p->spec.name);
  }
  return out;
}

void ParameterPanel::setSelectedPipelines(const std::vector<std::string>& names) {
  for (auto& p : pipelines_) {
    const QSignalBlocker block(p->run);
    p->run->setChecked(std::find(names.begin(), names.end(), p->spec.name) != names.end());
  }
}

std::vector<std::string> ParameterPanel::assignments(const std::string& name) const {
  std::vector<std::string> out;
  for (const auto& row : rows_) {
    if (row->pipeline->spec.name != name) continue;
    const ConfigView& view = row->pipeline->views[row->view];
    const std::string text = view.GetText(*row->field);
    if (text != row->default_text) out.push_back(view.section() + "." + row->field->info->key + "=" + text);
  }
  return out;
}

PipelineSpec ParameterPanel::spec(const std::string& name) const {
  const Pipeline* p = find(name);
  if (p == nullptr) return {};
  PipelineSpec spec = p->spec;
  spec.seed = p->seed;
  spec.params.clear();
  for (const std::string& a : assignments(name)) {
    if (auto setting = ParseAssignment(a); setting.ok()) spec.params.push_back(std::move(*setting));
  }
  return spec;
}

void ParameterPanel::resetAll() {
  for (auto& row : rows_) {
    (void)row->pipeline->views[row->view].SetFromText(row->field->info->key, row->default_text);
    row->error->hide();
    row->editor->setStyleSheet("");
    row->inconsistent = false;
    showRowValue(*row);
  }
}

std::uint64_t ParameterPanel::seed() const {
  if (seed_->value() >= 0) return static_cast<std::uint64_t>(seed_->value());
  return pipelines_.empty() ? 1 : pipelines_.front()->seed;
}

void ParameterPanel::setSeed(std::uint64_t seed) {
  for (auto& p : pipelines_) setSeedOf(p->spec.name, seed);
}

std::uint64_t ParameterPanel::seedOf(const std::string& name) const {
  const Pipeline* p = find(name);
  return p ? p->seed : 1;
}

void ParameterPanel::setSeedOf(const std::string& name, std::uint64_t seed) {
  Pipeline* p = find(name);
  if (p == nullptr) return;
  p->seed = seed;
  const QSignalBlocker block(p->seed_box);
  p->seed_box->setValue(static_cast<int>(std::min<std::uint64_t>(seed, kMaxSeed)));
  showCommonSeed();
}

ParameterSet ParameterPanel::currentValues(const QString& name) const {
  ParameterSet set;
  set.name = name.toStdString();
  set.seed = seed();
  for (const auto& p : pipelines_) {
    if (p->seed != set.seed) set.seeds[p->spec.name] = p->seed;
    auto a = assignments(p->spec.name);
    if (!a.empty()) set.assignments[p->spec.name] = std::move(a);
  }
  return set;
}

void ParameterPanel::storeSet(const QString& name) {
  sets_[name] = currentValues(name);
  current_set_ = name;
  if (sets_box_->findText(name) < 0) sets_box_->addItem(name);
  sets_box_->setCurrentText(name);
}

bool ParameterPanel::saveSet(const QString& name) {
  if (isBuiltIn(name)) return false;
  storeSet(name);
  emit setsChanged();
  return true;
}

std::vector<ParameterSet> ParameterPanel::exportSets() const {
  std::vector<ParameterSet> out;
  for (const auto& [name, set] : sets_) {
    if (!isBuiltIn(name)) out.push_back(set);
  }
  return out;
}

void ParameterPanel::importSets(const std::vector<ParameterSet>& sets) {
  for (auto it = sets_.begin(); it != sets_.end();) {
    if (isBuiltIn(it->first)) {
      ++it;
      continue;
    }
    if (const int i = sets_box_->findText(it->first); i >= 0) sets_box_->removeItem(i);
    it = sets_.erase(it);
  }
  for (const ParameterSet& set : sets) {
    const QString name = QString::fromStdString(set.name);
    if (isBuiltIn(name)) continue;
    sets_[name] = set;
    sets_box_->addItem(name);
  }
  if (sets_.count(current_set_) == 0) current_set_ = "default";
  sets_box_->setCurrentText(current_set_);
}

bool ParameterPanel::loadSet(const QString& name) {
  const auto it = sets_.find(name);
  if (it == sets_.end()) return false;
  resetAll();
  for (auto& p : pipelines_) {
    setSeedOf(p->spec.name, it->second.SeedOf(p->spec.name));
    const auto a = it->second.assignments.find(p->spec.name);
    if (a == it->second.assignments.end()) continue;
    for (const std::string& assignment : a->second) (void)ApplyOverride(assignment, p->views);  // checked when read
  }
  for (auto& row : rows_) showRowValue(*row);
  current_set_ = name;
  sets_box_->setCurrentText(name);
  return true;
}

QString ParameterPanel::currentSetLabel() const {
  const auto it = sets_.find(current_set_);
  if (it == sets_.end()) return current_set_ + "*";
  const ParameterSet now = currentValues(current_set_);
  for (const auto& p : pipelines_) {
    if (it->second.SeedOf(p->spec.name) != now.SeedOf(p->spec.name)) return current_set_ + "*";
  }
  return it->second.assignments == now.assignments ? current_set_ : current_set_ + "*";
}

QStringList ParameterPanel::setNames() const {
  QStringList out;
  for (int i = 0; i < sets_box_->count(); ++i) out << sets_box_->itemText(i);
  return out;
}

ParameterTable ParameterPanel::compareTable(const QStringList& names) const {
  // Per pipeline, its seed and every parameter's value as the set gives it (over the defaults).
  std::vector<ColumnValues> columns;
  std::vector<std::string> column_names, order;
  for (const auto& p : pipelines_) order.push_back(p->spec.name);
  for (const QString& name : names) {
    const auto it = sets_.find(name);
    if (it == sets_.end()) continue;
    ColumnValues values;
    for (const auto& p : pipelines_) {
      PipelineSpec spec = p->spec;
      spec.params.clear();
      if (const auto a = it->second.assignments.find(spec.name); a != it->second.assignments.end()) {
        for (const std::string& text : a->second) {
          if (auto setting = ParseAssignment(text); setting.ok()) spec.params.push_back(*setting);
        }
      }
      ParamValues list{{"seed", std::to_string(it->second.SeedOf(spec.name))}};
      if (auto effective = EffectiveParameters(*registry_, spec); effective.ok())
        list.insert(list.end(), effective->begin(), effective->end());
      values[spec.name] = std::move(list);
    }
    columns.push_back(std::move(values));
    column_names.push_back(name.toStdString());
  }
  return CompareParameters(column_names, columns, order);
}

QString ParameterPanel::compareSets(const QString& a, const QString& b) const {
  if (sets_.count(a) == 0 || sets_.count(b) == 0) return tr("unknown parameter set");
  return QString::fromStdString(DifferencesText(compareTable({a, b})));
}

void ParameterPanel::setFilter(const QString& text) {
  if (search_->text() != text) {
    const QSignalBlocker block(search_);
    search_->setText(text);
  }
  for (auto& row : rows_) {
    const bool show = text.isEmpty() || row->search_text.contains(text, Qt::CaseInsensitive);
    for (QWidget* w : row->widgets) w->setVisible(show);
    if (!show) row->error->hide();
  }
}

}  // namespace locstudio
