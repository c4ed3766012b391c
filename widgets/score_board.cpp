#include "widgets/score_board.h"

#include <QFormLayout>
#include <QGroupBox>
#include <QHeaderView>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QTableWidget>
#include <QTextBrowser>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>
#include "widgets/run_compare_plot.h"
#include "widgets/scroll_body.h"

namespace ebba::widgets {

namespace {

constexpr int kBarSteps = 1000;

QString percent(double fraction) {
  return QString::number(100.0 * fraction, 'f', 1) + " %";
}

void showBar(QProgressBar* bar, double fraction) {
  const double f = std::isfinite(fraction) ? std::clamp(fraction, 0.0, 1.0) : 0.0;
  bar->setValue(static_cast<int>(std::lround(f * kBarSteps)));
  bar->setFormat(std::isfinite(fraction) ? percent(f) : QStringLiteral("–"));
  const char* colour = f < 0.4 ? "#d9534f" : f < 0.7 ? "#f0ad4e" : "#5cb85c";
  bar->setStyleSheet(QString("QProgressBar { border: 1px solid #aaa; border-radius: 2px; "
                             "text-align: center; max-height: 16px; }"
                             "QProgressBar::chunk { background: %1; }")
                         .arg(colour));
}

// A numeric cell that sorts by its value, not its text.
class NumberItem : public QTableWidgetItem {
 public:
  bool operator<(const QTableWidgetItem& other) const override {
    return data(Qt::UserRole).toDouble() < other.data(Qt::UserRole).toDouble();
  }
};

QTableWidgetItem* numberItem(double v, const QString& text) {
  auto* item = new NumberItem;
  item->setData(Qt::DisplayRole, text);
  item->setData(Qt::UserRole, v);
  item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
  return item;
}

}  // namespace

ScoreBoard::ScoreBoard(QWidget* parent) : QWidget(parent) {
  setObjectName("scoreBoard");
  auto* layout = new QVBoxLayout(scrollBody(this));
  layout->setContentsMargins(4, 4, 4, 4);

  operator_ = new QLabel(tr("Operator: –"));
  operator_->setObjectName("scoreOperator");
  QFont bold = operator_->font();
  bold.setBold(true);
  operator_->setFont(bold);
  layout->addWidget(operator_);

  auto* live = live_ = new QGroupBox(tr("Live scores"));
  auto* form = new QFormLayout(live);
  form->setVerticalSpacing(3);
  const QString names[5] = {tr("Accuracy"), tr("Efficiency"), tr("Stability"), tr("Completed"),
                            tr("Overall")};
  const QString tips[5] = {
      tr("Position accuracy: mean distance to the path, 0.1 m = 100 %, 0.5 m = 0 %"),
      tr("Energy per distance: 0.7 Wh/m = 100 %, 1.4 Wh/m = 0 % (robot-specific limits)"),
      tr("Mean dynamic stability angle dsa: 30° = 100 %, 0° = 0 %"),
      tr("Share of the track completed without a failure"),
      tr("Equally weighted mean of the criteria")};
  const char* object_names[5] = {"scoreAccuracy", "scoreEfficiency", "scoreStability",
                                 "scoreCompleted", "scoreOverall"};
  for (int i = 0; i < 5; ++i) {
    bars_[i] = new QProgressBar;
    bars_[i]->setObjectName(object_names[i]);
    bars_[i]->setRange(0, kBarSteps);
    bars_[i]->setToolTip(tips[i]);
    showBar(bars_[i], 0.0);
    auto* label = new QLabel(names[i]);
    label->setToolTip(tips[i]);
    if (i == 4) form->addRow(new QLabel);  // a gap before the overall score
    form->addRow(label, bars_[i]);
    if (i == 2) {
      failures_ = new QLabel("0");
      failures_->setObjectName("scoreFailures");
      failures_->setToolTip(tr("Tip-overs and belly contacts on this run"));
      form->addRow(tr("Failures"), failures_);
    }
  }
  layout->addWidget(live);

  auto* report_page = report_page_ = new QWidget;
  auto* report_layout = new QVBoxLayout(report_page);
  report_layout->setContentsMargins(0, 0, 0, 0);
  report_ = new QTextBrowser;
  report_->setObjectName("scoreReport");
  report_layout->addWidget(report_);
  auto* close = new QPushButton(tr("Close report"));
  close->setObjectName("scoreCloseReport");
  connect(close, &QPushButton::clicked, this, [this] {
    showLive();
    emit reportClosed();
  });
  report_layout->addWidget(close, 0, Qt::AlignRight);
  layout->addWidget(report_page, 1);

  compare_page_ = new QGroupBox(tr("Run comparison"));
  auto* compare_layout = new QVBoxLayout(compare_page_);
  compare_layout->setContentsMargins(2, 2, 2, 2);
  compare_ = new RunComparePlot;
  compare_layout->addWidget(compare_);
  connect(compare_, &RunComparePlot::closed, this, &ScoreBoard::showLive);
  layout->addWidget(compare_page_, 2);
  showLive();

  auto* past = new QGroupBox(tr("Past runs"));
  auto* past_layout = new QVBoxLayout(past);
  past_layout->setContentsMargins(2, 2, 2, 2);
  table_ = new QTableWidget(0, 10);
  table_->setObjectName("scorePastRuns");
  table_->setHorizontalHeaderLabels({tr("Date"), tr("Operator"), tr("Mode"), tr("Track"),
                                     tr("Acc. %"), tr("Eff. %"), tr("Stab. %"), tr("Fail."),
                                     tr("Compl. %"), tr("Overall %")});
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::ExtendedSelection);  // two rows to compare
  table_->setAlternatingRowColors(true);
  table_->verticalHeader()->hide();
  table_->verticalHeader()->setDefaultSectionSize(table_->fontMetrics().height() + 6);
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table_->horizontalHeader()->setStretchLastSection(true);
  past_layout->addWidget(table_);
  compare_button_ = new QPushButton(tr("Compare the two selected runs"));
  compare_button_->setObjectName("scoreCompareRuns");
  past_layout->addWidget(compare_button_, 0, Qt::AlignRight);
  connect(table_, &QTableWidget::itemSelectionChanged, this, &ScoreBoard::updateCompareButton);
  connect(compare_button_, &QPushButton::clicked, this, [this] {
    const std::vector<int> rows = selectedRuns();
    if (rows.size() == 2) emit compareRequested(rows[0], rows[1]);
  });
  updateCompareButton();
  layout->addWidget(past, 1);
  fitScrollBody(this, 140);
}

void ScoreBoard::setScores(const ScoreValues& s) {
  scores_ = s;
  showBar(bars_[0], s.accuracy);
  showBar(bars_[1], s.efficiency);
  showBar(bars_[2], s.stability);
  showBar(bars_[3], s.completed);
  showBar(bars_[4], s.overall);
  failures_->setText(QString::number(s.failures));
  failures_->setStyleSheet(s.failures > 0 ? "color: #c9302c; font-weight: bold;" : "");
}

void ScoreBoard::setOperatorName(const QString& name) {
  operator_->setText(tr("Operator: %1").arg(name.isEmpty() ? QString("–") : name));
}

void ScoreBoard::showFinalReport(const RunRecord& run) {
  const ScoreValues& s = run.scores;
  int rank = 1;
  for (const auto& r : runs_) rank += r.track == run.track && r.scores.overall > s.overall;
  int on_track = 1;
  for (const auto& r : runs_) on_track += r.track == run.track;
  QString html;
  html += QString("<h3>%1 – %2</h3>").arg(run.track.toHtmlEscaped(), run.mode.toHtmlEscaped());
  html += tr("<p>Operator <b>%1</b>, %2, %3 s</p>")
              .arg(run.operator_name.toHtmlEscaped(), run.date.toHtmlEscaped())
              .arg(run.duration_s, 0, 'f', 1);
  html += "<table cellspacing='0' cellpadding='3' border='1'>";
  const std::pair<QString, double> rows[] = {{tr("Position accuracy"), s.accuracy},
                                             {tr("Efficiency"), s.efficiency},
                                             {tr("Stability"), s.stability},
                                             {tr("Completed"), s.completed}};
  for (const auto& [name, v] : rows) {
    html += QString("<tr><td>%1</td><td align='right'>%2</td></tr>").arg(name, percent(v));
  }
  html += tr("<tr><td>Failures</td><td align='right'>%1</td></tr>").arg(s.failures);
  html += tr("<tr><td><b>Overall</b></td><td align='right'><b>%1</b></td></tr>")
              .arg(percent(s.overall));
  html += "</table>";
  html += tr("<p>Rank %1 of %2 runs on this track.</p>").arg(rank).arg(on_track);
  report_->setHtml(html);
  setScores(s);
  live_->hide();
  compare_page_->hide();
  report_page_->show();
}

void ScoreBoard::showLive() {
  report_page_->hide();
  compare_page_->hide();
  live_->show();
}

bool ScoreBoard::isShowingComparison() const {
  return !compare_page_->isHidden();
}

std::vector<int> ScoreBoard::selectedRuns() const {
  std::vector<int> out;
  for (int row = 0; row < table_->rowCount(); ++row) {
    QTableWidgetItem* item = table_->item(row, 0);
    if (item && item->isSelected()) out.push_back(item->data(Qt::UserRole).toInt());
  }
  return out;
}

void ScoreBoard::updateCompareButton() {
  const std::vector<int> rows = selectedRuns();
  bool traced = rows.size() == 2;
  for (int r : rows) traced = traced && r >= 0 && r < int(runs_.size()) && !runs_[r].trace.empty();
  compare_button_->setEnabled(traced);
  compare_button_->setToolTip(
      traced ? tr("Both runs' scores along the path in one plot")
      : rows.size() != 2
          ? tr("Select two runs in the table (Ctrl+click) to compare their score traces")
          : tr("A selected run has no score trace (it was stored by an older EBBA)"));
}

void ScoreBoard::showComparison(int a, int b, const QStringList& leads) {
  if (a < 0 || b < 0 || a >= int(runs_.size()) || b >= int(runs_.size())) return;
  compare_->setRuns(runs_[a], runs_[b], leads);
  live_->hide();
  report_page_->hide();
  compare_page_->show();
}

bool ScoreBoard::isShowingReport() const {
  return !report_page_->isHidden();
}

void ScoreBoard::setPastRuns(const std::vector<RunRecord>& runs) {
  runs_ = runs;
  table_->setSortingEnabled(false);
  table_->setRowCount(static_cast<int>(runs.size()));
  for (int r = 0; r < static_cast<int>(runs.size()); ++r) {
    const RunRecord& run = runs[r];
    auto* date = new QTableWidgetItem(run.date);
    date->setData(Qt::UserRole, r);  // the run's index, whatever the sorting
    table_->setItem(r, 0, date);
    table_->setItem(r, 1, new QTableWidgetItem(run.operator_name));
    table_->setItem(r, 2, new QTableWidgetItem(run.mode));
    table_->setItem(r, 3, new QTableWidgetItem(run.track));
    const double v[3] = {run.scores.accuracy, run.scores.efficiency, run.scores.stability};
    for (int c = 0; c < 3; ++c) {
      table_->setItem(r, 4 + c, numberItem(v[c], QString::number(100 * v[c], 'f', 1)));
    }
    table_->setItem(r, 7, numberItem(run.scores.failures, QString::number(run.scores.failures)));
    table_->setItem(
        r, 8,
        numberItem(run.scores.completed, QString::number(100 * run.scores.completed, 'f', 0)));
    table_->setItem(
        r, 9, numberItem(run.scores.overall, QString::number(100 * run.scores.overall, 'f', 1)));
  }
  table_->setSortingEnabled(true);
  updateCompareButton();
}

}  // namespace ebba::widgets
