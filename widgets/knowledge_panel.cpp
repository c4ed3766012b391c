#include "widgets/knowledge_panel.h"

#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QTabWidget>
#include <QTableWidget>
#include <QToolButton>
#include <QTreeWidget>
#include <QVBoxLayout>

#include <algorithm>
#include "widgets/scroll_body.h"

#include "control/behavior.h"
#include "widgets/model_slice_plot.h"

namespace ebba::widgets {

namespace {

QString number(double v) {
  return QString::number(v, 'g', 5);
}

constexpr int kRankFixedColumns = 5;  // case, s_c, s_a, s_z, count; then the behavior

}  // namespace

KnowledgePanel::KnowledgePanel(QWidget* parent) : QWidget(parent) {
  setObjectName("knowledgePanel");
  auto* layout = new QVBoxLayout(scrollBody(this));
  layout->setContentsMargins(4, 4, 4, 4);
  layout->setSpacing(4);

  auto* form = new QFormLayout;
  form->setVerticalSpacing(3);
  form->setFieldGrowthPolicy(QFormLayout::AllNonFixedFieldsGrow);
  form->setRowWrapPolicy(QFormLayout::WrapLongRows);
  // Library, knowledge base, evaluations and merge / export: a collapsible section, so that the
  // panel fits a short window with the ranking and the slice in view.
  details_ = new QWidget;
  details_->setObjectName("knowledgeDetails");
  auto* details_layout = new QVBoxLayout(details_);
  details_layout->setContentsMargins(0, 0, 0, 0);
  details_layout->setSpacing(3);
  auto* details_form = new QFormLayout;
  details_form->setVerticalSpacing(3);
  details_form->setFieldGrowthPolicy(QFormLayout::AllNonFixedFieldsGrow);
  details_form->setRowWrapPolicy(QFormLayout::WrapLongRows);
  details_layout->addLayout(details_form);
  library_ = new QLabel(tr("–"));
  library_->setObjectName("knowledgeLibrary");
  library_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  library_->setMinimumWidth(80);
  library_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
  details_form->addRow(tr("Library"), library_);
  kb_id_ = new QLabel(tr("–"));
  kb_id_->setObjectName("knowledgeBaseId");
  kb_id_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  details_form->addRow(tr("Knowledge base"), kb_id_);
  operator_ = new QLineEdit;
  operator_->setObjectName("knowledgeOperator");
  operator_->setPlaceholderText(tr("who operates (recorded with every experience)"));
  connect(operator_, &QLineEdit::editingFinished, this, [this] {
    if (operator_->isModified()) {
      operator_->setModified(false);
      emit operatorNameChanged(operator_->text().trimmed());
    }
  });
  form->addRow(tr("Operator"), operator_);
  record_ = new QPushButton;
  record_->setObjectName("knowledgeRecord");
  record_->setCheckable(true);
  record_->setToolTip(tr("Store every evaluated behavior as an experience (b, z, p)"));
  connect(record_, &QPushButton::toggled, this, [this](bool on) {
    showRecording(on);
    emit recordingToggled(on);
  });
  form->addRow(tr("Recording"), record_);
  session_ = new QLabel("0");
  session_->setObjectName("knowledgeSessionCount");
  session_->setToolTip(tr("Experiences recorded in this session"));
  form->addRow(tr("This session"), session_);
  evaluations_ = new QLabel("–");
  evaluations_->setObjectName("knowledgeEvaluations");
  evaluations_->setToolTip(tr("Mean number of evaluations per behavior in the knowledge base"));
  details_form->addRow(tr("Evaluations / behavior"), evaluations_);
  layout->addLayout(form);
  details_toggle_ = new QToolButton;
  details_toggle_->setObjectName("knowledgeDetailsToggle");
  details_toggle_->setCheckable(true);
  details_toggle_->setAutoRaise(true);
  details_toggle_->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
  details_toggle_->setText(tr("Library and knowledge base"));
  details_toggle_->setFocusPolicy(Qt::TabFocus);
  connect(details_toggle_, &QToolButton::toggled, this, &KnowledgePanel::setDetailsVisible);
  layout->addWidget(details_toggle_);
  layout->addWidget(details_);

  auto* buttons = new QHBoxLayout;
  auto* merge = new QPushButton(tr("Merge…"));
  merge->setObjectName("knowledgeMerge");
  merge->setToolTip(tr("Merge another knowledge base into this one"));
  connect(merge, &QPushButton::clicked, this, [this] {
    const QString f =
        QFileDialog::getOpenFileName(this, tr("Merge knowledge base"), last_dir_,
                                     tr("Knowledge bases (*.db *.sqlite *.csv);;All (*)"));
    if (f.isEmpty()) return;
    last_dir_ = QFileInfo(f).absolutePath();
    emit mergeRequested(f);
  });
  auto* exp = new QPushButton(tr("Export…"));
  exp->setObjectName("knowledgeExport");
  exp->setToolTip(tr("Export the knowledge base (experiences as CSV)"));
  connect(exp, &QPushButton::clicked, this, [this] {
    const QString f = QFileDialog::getSaveFileName(this, tr("Export knowledge base"), last_dir_,
                                                   tr("CSV (*.csv);;All (*)"));
    if (f.isEmpty()) return;
    last_dir_ = QFileInfo(f).absolutePath();
    emit exportRequested(f);
  });
  buttons->addWidget(merge);
  buttons->addWidget(exp);
  buttons->addStretch(1);
  details_layout->addLayout(buttons);

  tabs_ = new QTabWidget;
  tabs_->setObjectName("knowledgeTabs");
  tabs_->setDocumentMode(true);
  experience_ = new QTreeWidget;
  experience_->setObjectName("knowledgeLastExperience");
  experience_->setColumnCount(3);
  experience_->setHeaderLabels({tr("Feature"), tr("Value"), tr("Unit")});
  experience_->setRootIsDecorated(true);
  experience_->setUniformRowHeights(true);
  experience_->header()->setStretchLastSection(false);
  experience_->header()->setSectionResizeMode(0, QHeaderView::ResizeToContents);
  experience_->header()->setSectionResizeMode(1, QHeaderView::Stretch);
  experience_->header()->setSectionResizeMode(2, QHeaderView::ResizeToContents);
  tabs_->addTab(experience_, tr("Last experience"));

  ranking_ = new QTableWidget(0, kRankFixedColumns + control::kBehaviorSize);
  ranking_->setObjectName("knowledgeRanking");
  QStringList headers = {tr("Case"), "s_c", "s_a", "s_z", tr("Count")};
  for (int i = 0; i < control::kBehaviorSize; ++i) headers << control::paramInfo()[i].name;
  ranking_->setHorizontalHeaderLabels(headers);
  for (int i = 0; i < control::kBehaviorSize; ++i) {
    const auto& p = control::paramInfo()[i];
    ranking_->horizontalHeaderItem(kRankFixedColumns + i)
        ->setToolTip(*p.unit ? QStringLiteral("%1 [%2]").arg(p.name, p.unit) : QString(p.name));
  }
  ranking_->horizontalHeaderItem(1)->setToolTip(tr("case similarity"));
  ranking_->horizontalHeaderItem(2)->setToolTip(tr("action (performance) similarity"));
  ranking_->horizontalHeaderItem(3)->setToolTip(tr("state context similarity"));
  ranking_->horizontalHeaderItem(4)->setToolTip(tr("evaluations of the case's behavior"));
  ranking_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  ranking_->setSelectionBehavior(QAbstractItemView::SelectRows);
  ranking_->setAlternatingRowColors(true);
  ranking_->verticalHeader()->setDefaultSectionSize(ranking_->fontMetrics().height() + 6);
  ranking_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  ranking_->setHorizontalScrollMode(QAbstractItemView::ScrollPerPixel);
  tabs_->addTab(ranking_, tr("Case ranking"));

  slice_ = new ModelSlicePlot;
  std::vector<FeatureSpec> params;
  for (const auto& p : control::paramInfo()) params.push_back({p.name, p.unit, 0.0, 1.0});
  slice_->setParameters(params, static_cast<int>(control::Param::t_cycle));
  tabs_->addTab(slice_, tr("Model slice"));
  layout->addWidget(tabs_, 1);

  showRecording(false);
  setLastExperience({});
  setDetailsVisible(false);
  fitScrollBody(this, 160);
}

void KnowledgePanel::showPage(Page page) {
  tabs_->setCurrentIndex(static_cast<int>(page));
}

KnowledgePanel::Page KnowledgePanel::page() const {
  return static_cast<Page>(tabs_->currentIndex());
}

void KnowledgePanel::setDetailsVisible(bool visible) {
  details_->setVisible(visible);
  const QSignalBlocker block(details_toggle_);
  details_toggle_->setChecked(visible);
  details_toggle_->setArrowType(visible ? Qt::DownArrow : Qt::RightArrow);
  layout()->invalidate();
  updateGeometry();
}

bool KnowledgePanel::detailsVisible() const {
  return !details_->isHidden();
}

void KnowledgePanel::setFeatures(const std::vector<FeatureSpec>& context,
                                 const std::vector<FeatureSpec>& performance) {
  context_ = context;
  performance_ = performance;
  slice_->setFeatures(performance, 0);
}

void KnowledgePanel::setLibraryPath(const QString& path) {
  library_->setText(path.isEmpty() ? tr("–") : path);
  library_->setToolTip(path);
  details_toggle_->setToolTip(path.isEmpty() ? tr("Library and knowledge base")
                                             : tr("Library: %1").arg(path));
}

void KnowledgePanel::setKnowledgeBaseId(const QString& id) {
  kb_id_->setText(id.isEmpty() ? tr("–") : id);
}

void KnowledgePanel::setRecording(bool on) {
  const QSignalBlocker block(record_);
  record_->setChecked(on);
  showRecording(on);
}

bool KnowledgePanel::isRecording() const {
  return record_->isChecked();
}

void KnowledgePanel::showRecording(bool on) {
  record_->setText(on ? tr("● Recording") : tr("○ Not recording"));
  record_->setStyleSheet(on ? "QPushButton { color: #c9302c; font-weight: bold; }" : "");
}

void KnowledgePanel::setOperatorName(const QString& name) {
  if (operator_->hasFocus() && operator_->isModified()) return;  // the operator is typing
  operator_->setText(name);
  operator_->setModified(false);
}

QString KnowledgePanel::operatorName() const {
  return operator_->text().trimmed();
}

void KnowledgePanel::setSessionExperiences(int count) {
  session_->setText(QString::number(count));
}

void KnowledgePanel::setEvaluationsPerBehavior(double mean) {
  evaluations_->setText(QString::number(mean, 'f', 1));
}

void KnowledgePanel::setLastExperience(const ExperienceView& e) {
  experience_->clear();
  auto section = [&](const QString& title, const std::vector<double>& values, auto name_of) {
    auto* top = new QTreeWidgetItem(experience_, {title});
    QFont bold = top->font(0);
    bold.setBold(true);
    top->setFont(0, bold);
    for (size_t i = 0; i < values.size(); ++i) {
      const auto [name, unit] = name_of(i);
      new QTreeWidgetItem(top, {name, number(values[i]), unit});
    }
    top->setExpanded(true);
  };
  auto spec_name = [](const std::vector<FeatureSpec>& specs, const char* prefix) {
    return [&specs, prefix](size_t i) {
      if (i < specs.size()) {
        return std::pair(QString::fromStdString(specs[i].name),
                         QString::fromStdString(specs[i].unit));
      }
      return std::pair(QString("%1%2").arg(prefix).arg(i), QString());
    };
  };
  section(tr("behavior b"), e.b, [](size_t i) {
    if (i < static_cast<size_t>(control::kBehaviorSize)) {
      const auto& p = control::paramInfo()[i];
      return std::pair(QString(p.name), QString(p.unit));
    }
    return std::pair(QString("b%1").arg(i), QString());
  });
  section(tr("state context z"), e.z, spec_name(context_, "z"));
  section(tr("performance p"), e.p, spec_name(performance_, "p"));
}

void KnowledgePanel::setCaseRanking(const std::vector<CaseRankRow>& rows) {
  ranking_rows_ = rows;
  const int n = std::min(static_cast<int>(rows.size()), top_n_);
  ranking_->setRowCount(n);
  const int chosen = chosenRow();
  QFont bold = ranking_->font();
  bold.setBold(true);
  for (int r = 0; r < n; ++r) {
    const CaseRankRow& c = rows[r];
    const bool is_chosen = r == chosen;
    QStringList cells = {
        (is_chosen ? QStringLiteral("★ ") : QString()) + QString::number(c.case_id),
        QString::number(c.s_c, 'f', 3), QString::number(c.s_a, 'f', 3),
        QString::number(c.s_z, 'f', 3), QString::number(c.counter)};
    for (int i = 0; i < control::kBehaviorSize; ++i) {
      cells << (i < static_cast<int>(c.behavior.size()) ? number(c.behavior[i]) : QString("–"));
    }
    for (int col = 0; col < cells.size(); ++col) {
      auto* item = new QTableWidgetItem(cells[col]);
      item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
      if (is_chosen) {
        item->setFont(bold);
        item->setBackground(QColor("#dff0d8"));
        item->setToolTip(tr("the case the configurator applies"));
      }
      ranking_->setItem(r, col, item);
    }
  }
}

void KnowledgePanel::setChosenCase(int case_id) {
  chosen_case_ = case_id;
  setCaseRanking(ranking_rows_);
}

int KnowledgePanel::chosenRow() const {
  const int n = std::min(static_cast<int>(ranking_rows_.size()), top_n_);
  for (int r = 0; r < n; ++r) {
    if (ranking_rows_[r].chosen) return r;
  }
  for (int r = 0; r < n; ++r) {
    if (chosen_case_ >= 0 && ranking_rows_[r].case_id == chosen_case_) return r;
  }
  return -1;
}

void KnowledgePanel::setTopN(int n) {
  top_n_ = std::max(n, 1);
  setCaseRanking(ranking_rows_);
}

}  // namespace ebba::widgets
