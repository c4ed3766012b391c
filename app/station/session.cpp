#include "app/station/session.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "adaptation/experience.h"
#include "core/input_error.h"

namespace ebba::app {

namespace {
template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;
}  // namespace

Session::Session(const Scenario& scenario, const SessionOptions& options)
    : scenario_(scenario), options_(options), prio_(options.prioritization) {
  prio_.validate();
  station_ = std::make_unique<Station>(scenario_, options_.station);
  scorer_ = std::make_unique<RunScorer>(*station_);
  run_started_utc_ = adaptation::isoUtcNow();
  slice_.param = static_cast<int>(control::Param::t_cycle);
  // The Session's hooks run first, so that what a front end adds sees their results.
  listeners_.push_back(station_->addControlListener([this](Station&) { onControl(); }));
  listeners_.push_back(station_->addExperienceListener(
      [this](Station&, const adaptation::Experience& e) { onExperience(e); }));
  loadHistory();
  if (options_.recording) setRecording(true);
  if (options_.mode != Mode::Manual) setMode(options_.mode);
  updateEvaluating();
  publishView();
}

void Session::updateEvaluating() {
  // Experiences are kept when recorded, or learned by the configurator that drives (and
  // --wait-for-evaluation needs them evaluated): only then must the follower hold its commands
  // for whole evaluation cycles.
  const bool learning =
      isAutonomous(mode_) && (options_.autonomous.learn || options_.autonomous.wait_for_evaluation);
  station_->setEvaluating(recording_ || learning);
}

Session::~Session() {
  for (Station::ListenerId id : listeners_) station_->removeListener(id);
}

void Session::post(SessionCommand c) {
  station_->post([this, c = std::move(c)](Station&) {
    try {
      apply(c);
    } catch (const std::exception& e) {
      error_ = e.what();
      ++error_count_;
    }
    publishView();
  });
}

void Session::apply(const SessionCommand& c) {
  Station& st = *station_;
  std::visit(
      Overloaded{
          [&](const command::SetBehavior& x) {
            if (mode_ != Mode::Manual) {
              throw InputError(std::string("the configurator drives in ") + modeLabel(mode_) +
                               " mode: switch to manual to edit");
            }
            st.setBehavior(x.behavior);
          },
          [&](const command::Drive& x) {
            st.setFollowPath(false);
            st.setVelocity(x.velocity);
          },
          [&](const command::Stop&) { st.stop(); },
          [&](const command::FollowPath& x) { st.setFollowPath(x.on); },
          [&](const command::ResetToPath&) { st.resetToNearestPathPoint(); },
          [&](const command::SetMode& x) { setMode(x.mode); },
          [&](const command::SetRecording& x) { setRecording(x.on); },
          [&](const command::SetLearning& x) {
            options_.autonomous.learn = x.on;
            if (cbr_) cbr_->setLearning(x.on);
            if (model_) model_->setLearning(x.on);
            updateEvaluating();
          },
          [&](const command::SetPrioritization& x) {
            x.prioritization.validate();
            prio_ = x.prioritization;
            if (cbr_) cbr_->setPrioritization(prio_);
            if (model_) model_->setPrioritization(prio_);
          },
          [&](const command::SetOperator& x) {
            if (x.name.empty()) throw InputError("operator: the name is empty");
            options_.recorder.operator_name = x.name;
            options_.recorder.session.clear();  // a new operator: a new session
            options_.recorder.label.clear();
            if (recorder_) {
              recorder_.reset();
              setRecording(recording_);
            }
          },
          [&](const command::SetSliceAxes& x) {
            if (x.param < 0 || x.param >= control::kBehaviorSize) {
              throw InputError("model slice: no behavior parameter " + std::to_string(x.param));
            }
            if (x.feature < 0 || x.feature >= adaptation::kPerformanceSize) {
              throw InputError("model slice: no performance feature " + std::to_string(x.feature));
            }
            slice_.param = x.param;
            slice_.feature = x.feature;
            slice_decision_time_ = -2.0;  // recompute
          },
          [&](const command::NewRun&) { closeRun(); },
      },
      c);
}

void Session::setRecording(bool on) {
  if (on && recorder_ && !recorder_->stillAtPath()) {
    // The file was moved, deleted or replaced since: the open recorder would go on writing into
    // a file that is not at the path. A new recorder stores into the library at the path.
    recorder_.reset();
  }
  if (on && !recorder_) {
    if (options_.library.empty()) throw InputError("recording: no library is open");
    RecorderOptions ro = options_.recorder;
    ro.library = options_.library;
    recorder_ = std::make_unique<ExperienceRecorder>(scenario_.robot->name, ro);
    // Keep the generated session and label, so that a pause in recording is the same session.
    options_.recorder.session = recorder_->options().session;
    options_.recorder.label = recorder_->options().label;
  }
  recording_ = on;
  updateEvaluating();
}

AutonomousMode& Session::configurator(Mode m) {
  std::unique_ptr<AutonomousMode>& slot = m == Mode::CaseBased ? cbr_ : model_;
  if (!slot) {
    if (options_.library.empty()) {
      throw InputError(std::string(modeLabel(m)) + " mode needs a behavior library");
    }
    const adaptation::BehaviorLibrary lib =
        options_.create_library
            ? ExperienceRecorder::openOrCreate(options_.library, scenario_.robot->name)
            : adaptation::BehaviorLibrary::open(options_.library, scenario_.robot->name);
    AutonomousOptions o = options_.autonomous;
    o.mode = m;
    std::unique_ptr<adaptation::PerformanceModel> trained;
    if (m == Mode::ModelBased && !options_.model_file.empty()) {
      trained = std::make_unique<adaptation::PerformanceModel>(
          adaptation::PerformanceModel::load(options_.model_file, scenario_.robot->name));
    }
    slot = std::make_unique<AutonomousMode>(*station_, lib, o, std::move(trained));
    slot->setPrioritization(prio_);
  }
  return *slot;
}

void Session::setMode(Mode m) {
  if (m == mode_) return;
  if (isAutonomous(m)) configurator(m);  // may throw: the mode stays as it was
  if (cbr_) cbr_->setEnabled(m == Mode::CaseBased);
  if (model_) model_->setEnabled(m == Mode::ModelBased);
  closeRun();  // each mode is scored as its own run
  mode_ = m;
  // With eq. 3.9 the Station sets the step lengths for each command itself; with the other
  // sources the configurator's choice stands until it infers again.
  station_->setConfiguratorDrives(isAutonomous(m) &&
                                  options_.autonomous.velocity_source != VelocitySource::Eq39);
  updateEvaluating();
}

void Session::closeRun() {
  // A run that got under way is kept (a robot swaying at the start is none); its end of path
  // may already have been recorded.
  if (!run_reported_ && scorer_->wasUnderWay()) finishRun(currentRun());
  scorer_ = std::make_unique<RunScorer>(*station_);
  run_started_utc_ = adaptation::isoUtcNow();
  run_started_s_ = station_->time();
  run_reported_ = false;
  ++run_index_;
}

RunRecord Session::currentRun() const {
  RunRecord r;
  r.started_utc = run_started_utc_;
  r.robot = scenario_.robot->name;
  r.track = scenario_.track->name;
  r.operator_name = options_.recorder.operator_name;
  r.mode = mode_;
  r.scores = scorer_->scores();
  r.duration_s = station_->time() - run_started_s_;
  r.trace = std::make_shared<const std::vector<adaptation::RunTracePoint>>(scorer_->closedTrace());
  return r;
}

void Session::loadHistory() {
  auto history = std::make_shared<std::vector<RunRecord>>();
  history_ = history;
  if (options_.library.empty() || !std::filesystem::exists(options_.library)) return;
  try {
    const auto lib = adaptation::BehaviorLibrary::open(options_.library, scenario_.robot->name);
    for (const adaptation::RunEntry& e : lib.runs()) {
      RunRecord r;
      r.started_utc = e.started;
      r.robot = e.robot;
      r.track = e.track;
      r.operator_name = e.operator_name;
      r.mode = parseMode(e.mode, options_.library + ": run " + std::to_string(e.id) + " mode");
      r.scores.accuracy = e.accuracy;
      r.scores.efficiency = e.efficiency;
      r.scores.stability = e.stability;
      r.scores.failures = e.failures;
      r.scores.completed = e.completed;
      r.scores.progress = e.progress;
      r.scores.overall = e.overall;
      r.duration_s = e.duration_s;
      r.library_id = e.id;
      r.trace = std::make_shared<const std::vector<adaptation::RunTracePoint>>(lib.runTrace(e.id));
      history->push_back(std::move(r));
    }
  } catch (const std::exception& e) {
    error_ = e.what();
    ++error_count_;
  }
}

void Session::finishRun(RunRecord r) {
  if (options_.store_runs && !options_.library.empty()) {
    // The run history travels with the knowledge it scored (table runs of the library).
    try {
      adaptation::BehaviorLibrary lib =
          options_.create_library
              ? ExperienceRecorder::openOrCreate(options_.library, scenario_.robot->name)
              : adaptation::BehaviorLibrary::open(options_.library, scenario_.robot->name);
      adaptation::RunEntry e;
      e.started = r.started_utc;
      e.robot = r.robot;
      e.track = r.track;
      e.operator_name = r.operator_name;
      e.mode = modeName(r.mode);
      e.duration_s = r.duration_s;
      e.accuracy = r.scores.accuracy;
      e.efficiency = r.scores.efficiency;
      e.stability = r.scores.stability;
      e.failures = r.scores.failures;
      e.completed = r.scores.completed;
      e.progress = r.scores.progress;
      e.overall = r.scores.overall;
      e.settings =
          nlohmann::json{{"seed", options_.station.sim.seed},
                         {"prioritization", prio_.name},
                         {"k", options_.autonomous.k},
                         {"merge", adaptation::toString(options_.autonomous.merge)},
                         {"context_exponent", options_.autonomous.context_exponent.value_or(
                                                  lib.effectiveContextExponent())},
                         {"learn", options_.autonomous.learn},
                         {"max_velocity", station_->follower().options().max_velocity_x}}
              .dump();
      if (r.trace) e.trace = *r.trace;
      r.library_id = lib.storeRun(e);
    } catch (const std::exception& e) {
      error_ = std::string("the run could not be stored: ") + e.what();
      ++error_count_;
    }
  }
  finished_runs_.push_back(std::move(r));
}

// The configurator of a mode, if made (unique_ptr::get of a const member is still the object's
// own pointer: the const overload needs no cast).
AutonomousMode* Session::configuratorOf(Mode m) const {
  switch (m) {
    case Mode::Manual:
      return nullptr;
    case Mode::CaseBased:
      return cbr_.get();
    case Mode::ModelBased:
      return model_.get();
  }
  return nullptr;
}

AutonomousMode* Session::active() {
  return configuratorOf(mode_);
}

const AutonomousMode* Session::autonomous() const {
  return configuratorOf(mode_);
}

void Session::onControl() {
  Station& st = *station_;
  scorer_->sample(st);
  if (AutonomousMode* a = active()) a->onControl(st);
  // The end of the path closes the run's record once (the scorer keeps counting until the
  // front end stops or a new run starts).
  if (st.status().path_done && !run_reported_) {
    finishRun(currentRun());
    run_reported_ = true;
  }
  if (st.time() >= next_view_s_) publishView();
}

void Session::onExperience(const adaptation::Experience& e) {
  // The configurator retains first (as it would on the robot), then the experience is stored.
  if (AutonomousMode* a = active()) a->onExperience(e);
  if (recording_ && recorder_) {
    const adaptation::Experience stored = recorder_->store(e);
    for (auto& f : stored_listeners_) f(stored);
  }
}

void Session::computeSlice() {
  const AutonomousMode* a = autonomous();
  if (!a || !a->model() || a->lastDecision().time_s < 0.0) {
    slice_.x.clear();
    slice_.mean.clear();
    slice_.std.clear();
    return;
  }
  const Decision& d = a->lastDecision();
  if (d.time_s == slice_decision_time_) return;
  slice_decision_time_ = d.time_s;
  slice_.x.clear();
  slice_.mean.clear();
  slice_.std.clear();
  const auto& adaptable = a->model()->adaptable();
  if (std::find(adaptable.begin(), adaptable.end(), slice_.param) == adaptable.end()) {
    if (adaptable.empty()) return;
    slice_.param = adaptable.front();
  }
  for (const auto& pt : a->model()->slice(slice_.param, options_.slice_steps, d.behavior, d.z)) {
    slice_.x.push_back(pt.value);
    slice_.mean.push_back(pt.prediction.mean[slice_.feature]);
    slice_.std.push_back(pt.prediction.std[slice_.feature]);
  }
  sliceObservations(*a->model(), a->modelExperiences(), d);
}

void Session::sliceObservations(const adaptation::PerformanceModel& model,
                                const std::vector<adaptation::Experience>& experiences,
                                const Decision& d) {
  slice_.observed_x.clear();
  slice_.observed_y.clear();
  const auto& adaptable = model.adaptable();
  const int along = static_cast<int>(std::find(adaptable.begin(), adaptable.end(), slice_.param) -
                                     adaptable.begin());
  const Eigen::VectorXd at = model.input(d.behavior, d.z);
  const Eigen::VectorXd& l = model.sogpr().hyperparameters().lengthscales;
  // Near: the squared distance in the other inputs, in lengthscales, below 1 (where the kernel
  // still holds the experience correlated with the slice's points, thesis eq. 6.1).
  std::vector<std::pair<double, size_t>> near;
  for (size_t i = 0; i < experiences.size(); ++i) {
    const adaptation::Experience& e = experiences[i];
    if (!std::isfinite(e.p[slice_.feature])) continue;
    const Eigen::VectorXd x = model.input(e.b, e.z);
    double d2 = 0.0;
    for (int k = 0; k < x.size(); ++k) {
      if (k == along) continue;
      const double u = (x(k) - at(k)) / l(l.size() > 1 ? k : 0);
      d2 += u * u;
    }
    if (std::isfinite(d2) && d2 < 1.0) near.emplace_back(d2, i);
  }
  std::sort(near.begin(), near.end());
  if (near.size() > ModelSliceView::kMaxObservations) near.resize(ModelSliceView::kMaxObservations);
  for (const auto& [d2, i] : near) {
    slice_.observed_x.push_back(experiences[i].b[slice_.param]);
    slice_.observed_y.push_back(experiences[i].p[slice_.feature]);
  }
}

void Session::publishView() {
  const Station& st = *station_;
  auto v = std::make_shared<SessionView>();
  v->time_s = st.time();
  v->mode = mode_;
  v->robot = scenario_.robot->name;
  v->track = scenario_.track->name;
  v->library = options_.library;
  v->operator_name = options_.recorder.operator_name;
  v->recording = recording_;
  v->learning = options_.autonomous.learn;
  v->recorded = recorder_ ? recorder_->stored() : 0;
  v->scores = scorer_->scores();
  v->run_index = run_index_;
  v->history = history_;
  v->finished_runs = finished_runs_;
  v->prioritization = prio_;
  if (const AutonomousMode* a = autonomous()) {
    v->decision = a->lastDecision();
    v->inferences = a->inferences();
    v->new_context_evaluations = a->newContextEvaluations();
    try {
      computeSlice();
    } catch (const std::exception& e) {
      error_ = e.what();
      ++error_count_;
    }
    v->slice = slice_;
  }
  v->error = error_;
  v->error_count = error_count_;
  next_view_s_ = st.time() + options_.view_period_s;
  std::lock_guard<std::mutex> lock(view_mutex_);
  view_ = std::move(v);
}

std::shared_ptr<const SessionView> Session::view() const {
  std::lock_guard<std::mutex> lock(view_mutex_);
  return view_;
}

Session::DriveResult Session::drive(double until_s, bool stop_at_path_end,
                                    const std::function<void(Session&)>& each_period) {
  Station& st = *station_;
  DriveResult r;
  while (st.time() < until_s - 1e-9) {
    if (each_period) each_period(*this);
    for (int i = 0; i < st.controlEvery(); ++i) {
      if (!st.step()) {
        r.diverged = true;
        r.path_done = st.status().path_done;
        publishView();
        return r;
      }
    }
    if (stop_at_path_end && st.status().path_done) break;
  }
  r.path_done = st.status().path_done;
  publishView();
  return r;
}

}  // namespace ebba::app
