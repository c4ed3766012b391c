// ebba-station: the operator station (Qt GUI).
#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <QAction>
#include <QApplication>
#include <QCommandLineParser>
#include <QDir>
#include <QElapsedTimer>
#include <QFileInfo>
#include <QMessageBox>
#include <QSettings>
#include <QSocketNotifier>
#include <QTimer>
#include <algorithm>
#include <cerrno>
#include <clocale>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "app/gui/main_window.h"
#include "app/station/configurator_options.h"
#include "control/controller_file.h"
#include "core/input_error.h"
#include "core/resources.h"
#include "widgets/run_control.h"
#include "widgets/scene_view.h"

namespace {

// SIGTERM and SIGINT close the window as Quit would (settings saved, the run closed, the
// library closed after its last experience): the handler only writes the signal's number into
// a pipe (async-signal-safe); the event loop reads it.
int g_signal_pipe[2] = {-1, -1};

void onTerminationSignal(int sig) {
  const unsigned char c = static_cast<unsigned char>(sig);
  const int saved = errno;
  [[maybe_unused]] const ssize_t n = ::write(g_signal_pipe[1], &c, 1);
  errno = saved;
}

bool installTerminationHandlers() {
  if (::pipe2(g_signal_pipe, O_CLOEXEC | O_NONBLOCK) != 0) return false;
  struct sigaction sa {};
  sa.sa_handler = onTerminationSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  return ::sigaction(SIGTERM, &sa, nullptr) == 0 && ::sigaction(SIGINT, &sa, nullptr) == 0;
}

// A start-up error: stderr, and for an operator who started the station from a desktop (no
// terminal to read) a dialog; a batch run (--quit-after) never waits for one.
int refuseToStart(const std::string& message, int status, bool interactive) {
  std::cerr << "ebba-station: error: " << message << "\n";
  if (interactive) {
    QMessageBox::critical(
        nullptr, QObject::tr("EBBA operator station"),
        QObject::tr("The station cannot start:\n\n%1").arg(QString::fromStdString(message)));
  }
  return status;
}

// The controller options' defaults: the thesis' controller.
const ebba::control::ControllerOptions kController;

// The command line of ebba-station, one member per option.
struct CommandLine {
  QCommandLineOption robot{"robot", "Shipped robot name or robot folder (default: the last).", "R"};
  QCommandLineOption track{"track", "Shipped track name or track YAML file (default: the last).",
                           "T"};
  QCommandLineOption package{"package-path",
                             "Folders where package:// URIs of URDF meshes are found, before "
                             "$ROS_PACKAGE_PATH (DIR[:DIR...], repeatable).",
                             "DIR"};
  QCommandLineOption library{"library", "Behavior library file to record into and adapt from.",
                             "FILE"};
  QCommandLineOption op{"operator", "Operator name for recordings and scores.", "NAME"};
  QCommandLineOption record{"record",
                            "Record from the start (refused, exit status 2, if the library "
                            "cannot hold experiences)."};
  QCommandLineOption follow{"follow-path", "Follow the track's path from the start."};
  QCommandLineOption mode{"mode",
                          "Start in this mode: manual, cbr (autonomous case-based) or model "
                          "(autonomous model-based); autonomous modes follow the path.",
                          "MODE", "manual"};
  // The configurators' options, as ebba run takes them (--k, --merge, --velocity-source, the
  // model-based search's --optimizer, --budget-s, ...).
  std::vector<QCommandLineOption> configurator = [] {
    std::vector<QCommandLineOption> v;
    for (const ebba::app::ConfiguratorOption& o : ebba::app::configuratorOptions()) {
      v.emplace_back(QString(o.name), QString(o.help),
                     o.value_name ? QString(o.value_name) : QString());
    }
    return v;
  }();
  QCommandLineOption shot{"screenshot", "Write a PNG of the whole window (with --quit-after).",
                          "FILE"};
  QCommandLineOption quit{"quit-after", "Run S seconds of simulated time, then quit.", "S"};
  QCommandLineOption stats{"stats",
                           "At exit, print JSON frame statistics of the GUI thread and the "
                           "simulation's real-time factor."};
  QCommandLineOption perception{
      "perception",
      "Where the state context comes from: ground-truth (the simulator's terrain) or sensed (the "
      "range sensors through the surface map; M shows the map, R the rays).",
      "P", "ground-truth"};
  QCommandLineOption perceptionPose{
      "perception-pose",
      "Sensed perception: place the points with the true pose (truth) or the robot's own "
      "contact odometry and IMU (odometry).",
      "POSE", "truth"};
  QCommandLineOption physics{"physics",
                             "The physics: robot (the robot's own, robot.yaml's physics: section) "
                             "or rigid (the defaults every robot was first tuned at: 1 ms, 40 "
                             "quickstep sweeps, the rigid velocity loop).",
                             "P", "robot"};
  QCommandLineOption showMap{"show-map",
                             "Show the sensed surface map from the start (key M; with "
                             "--perception sensed)."};
  QCommandLineOption showRays{"show-rays",
                              "Show the sensor rays from the start (key R; with --perception "
                              "sensed)."};
  QCommandLineOption maxVelocity{"max-velocity",
                                 "The path follower's top forward speed, m/s (0.01 - 1; default: "
                                 "the robot's, robot.yaml follower: max_velocity_x).",
                                 "VX"};
  QCommandLineOption speed{"speed", "Simulation speed: multiple of real time, 0 = max.", "X", "1"};
  QCommandLineOption windowSize{"window-size",
                                "Open the window W x H pixels (bounded by the screen) instead of "
                                "the saved or the default size (1280x800).",
                                "WxH"};
  // The walking controller's options, as ebba walk takes them.
  QCommandLineOption edrInhibition{
      "edr-inhibition", "The EDR's inhibition rule: axes (the thesis') or corner.", "RULE",
      ebba::control::edrInhibitionName(kController.edr_inhibition)};
  QCommandLineOption liftGuard{"lift-guard",
                               "A due lift waits at most S s for the COM over the staying feet "
                               "(0: off, the thesis).",
                               "S", QString::number(kController.lift_guard_s)};
  QCommandLineOption liftGuardMargin{"lift-guard-margin", "The lift guard's margin (m).", "M",
                                     QString::number(kController.lift_guard_margin)};
  QCommandLineOption attitudeGain{"attitude-gain",
                                  "Share of the inclination error the frame transform corrects.",
                                  "K", QString::number(kController.attitude_gain)};
  QCommandLineOption gravityComRate{
      "gravity-com-rate", "Rate (1/s) of the COM feedback on the gravity projection (0: off).", "R",
      QString::number(kController.gravity_com_rate)};
  QCommandLineOption controller{"controller",
                                "A controller file (YAML: edr_inhibition, lift_guard_s, "
                                "lift_guard_margin, attitude_gain, gravity_com_rate), e.g. "
                                "resources/controllers/quadruped_rough.yaml; the five options "
                                "above override it.",
                                "FILE"};
  QCommandLineOption compare{"compare",
                             "Open the Scores tab with runs A and B of the library's run history "
                             "compared along the path (ids of `ebba kb stats --runs`).",
                             "A,B"};

  void addTo(QCommandLineParser& parser) const {
    parser.setApplicationDescription(
        "EBBA operator station: drive and tune legged robots, record knowledge bases.");
    parser.addHelpOption();
    parser.addOptions({robot,           track,        package,        library,       op,
                       record,          follow,       mode,           perception,    perceptionPose,
                       showMap,         showRays,     shot,           quit,          speed,
                       stats,           windowSize,   compare,        edrInhibition, liftGuard,
                       liftGuardMargin, attitudeGain, gravityComRate, controller,    physics,
                       maxVelocity});
    for (const QCommandLineOption& o : configurator) parser.addOption(o);
  }
};

// What the command line asks for.
struct Launch {
  ebba::app::StationWindowOptions opts;
  double quit_after = -1.0;  // < 0: interactive
  QString shot;
  bool record = false, follow = false, show_map = false, show_rays = false, stats = false;
  std::vector<std::int64_t> compare;  // two run ids, or none
  bool interactive() const { return quit_after < 0.0; }
};

// A refusal of the command line: the message and the exit status.
struct Refusal {
  std::string message;
  int status = 2;
};

// --quit-after, --screenshot, --package-path and --speed.
std::optional<Refusal> parseRun(const QCommandLineParser& parser, const CommandLine& cl, Launch& l,
                                double* speed) {
  bool ok = true;
  if (parser.isSet(cl.quit)) {
    l.quit_after = parser.value(cl.quit).toDouble(&ok);
    if (!ok || l.quit_after < 0.0) {
      l.quit_after = 0.0;  // not interactive: no dialog for a batch run's mistake
      return Refusal{"--quit-after needs a number of seconds >= 0"};
    }
  }
  std::vector<std::string> packagePath;
  for (const QString& v : parser.values(cl.package)) {
    for (const QString& d : v.split(':', Qt::SkipEmptyParts))
      packagePath.push_back(d.toStdString());
  }
  if (parser.isSet(cl.package) && packagePath.empty())
    return Refusal{"--package-path needs a folder (DIR[:DIR...])"};
  ebba::setRobotPackagePath(packagePath);
  *speed = parser.value(cl.speed).toDouble(&ok);
  if (!ok || *speed < 0.0) return Refusal{"--speed needs a number >= 0"};
  l.shot = parser.value(cl.shot);
  if (!l.shot.isEmpty() && l.quit_after < 0.0) {
    l.quit_after = 0.0;
    return Refusal{"--screenshot needs --quit-after S"};
  }
  return std::nullopt;
}

// --mode, the configurators' options (--velocity-source, --k, ...), --perception,
// --perception-pose, --physics, --max-velocity, --show-map and --show-rays.
std::optional<Refusal> parseModes(const QCommandLineParser& parser, const CommandLine& cl,
                                  ebba::app::StationWindowOptions& o) {
  try {
    o.mode = ebba::app::parseMode(parser.value(cl.mode).toStdString());
    ebba::app::parseConfiguratorOptions(
        [&parser](const ebba::app::ConfiguratorOption& opt) -> std::optional<std::string> {
          if (!parser.isSet(opt.name)) return std::nullopt;
          if (!opt.value_name) return std::string();
          return parser.value(opt.name).toStdString();
        },
        "", o.autonomous);
  } catch (const ebba::InputError& e) {
    return Refusal{e.what()};
  }
  const std::string perception = parser.value(cl.perception).toStdString();
  if (!ebba::app::parsePerception(perception, &o.perception))
    return Refusal{"--perception must be sensed or ground-truth, not '" + perception + "'"};
  const std::string pose = parser.value(cl.perceptionPose).toStdString();
  if (!ebba::app::parsePerceptionPose(pose, &o.perception_pose))
    return Refusal{"--perception-pose must be truth or odometry, not '" + pose + "'"};
  const std::string physics = parser.value(cl.physics).toStdString();
  if (physics != "robot" && physics != "rigid")
    return Refusal{"--physics must be robot or rigid, not '" + physics + "'"};
  o.rigid_physics = physics == "rigid";
  if (parser.isSet(cl.maxVelocity)) {
    bool ok = false;
    const QString text = parser.value(cl.maxVelocity);
    const double v = text.toDouble(&ok);
    if (!ok || !(v >= ebba::RobotDescription::kMinFollowVelocity &&
                 v <= ebba::RobotDescription::kMaxFollowVelocity))
      return Refusal{"--max-velocity needs a speed from " +
                     QString::number(ebba::RobotDescription::kMinFollowVelocity).toStdString() +
                     " to " +
                     QString::number(ebba::RobotDescription::kMaxFollowVelocity).toStdString() +
                     " m/s, not '" + text.toStdString() + "'"};
    o.max_velocity = v;
  }
  if ((parser.isSet(cl.showMap) || parser.isSet(cl.showRays)) &&
      o.perception != ebba::app::Perception::Sensed)
    return Refusal{"--show-map and --show-rays need --perception sensed"};
  return std::nullopt;
}

// --controller FILE, then --edr-inhibition, --lift-guard, --lift-guard-margin, --attitude-gain,
// --gravity-com-rate on top of it: checked against the ranges ebba's commands accept.
std::optional<Refusal> parseController(const QCommandLineParser& parser, const CommandLine& cl,
                                       ebba::control::ControllerOptions& o) {
  using namespace ebba::control;
  if (parser.isSet(cl.controller)) {
    try {
      applyControllerFile(parser.value(cl.controller).toStdString(), o);
    } catch (const ebba::InputError& e) {
      return Refusal{std::string("--controller: ") + e.what()};
    }
  }
  const std::string rule = parser.isSet(cl.edrInhibition)
                               ? parser.value(cl.edrInhibition).toStdString()
                               : edrInhibitionName(o.edr_inhibition);
  if (!parseEdrInhibition(rule, &o.edr_inhibition))
    return Refusal{"--edr-inhibition must be axes or corner, not '" + rule + "'"};
  const struct {
    const QCommandLineOption& option;
    OptionRange range;
    double* value;
  } numbers[] = {{cl.liftGuard, kLiftGuardRange, &o.lift_guard_s},
                 {cl.liftGuardMargin, kLiftGuardMarginRange, &o.lift_guard_margin},
                 {cl.attitudeGain, kAttitudeGainRange, &o.attitude_gain},
                 {cl.gravityComRate, kGravityComRateRange, &o.gravity_com_rate}};
  for (const auto& n : numbers) {
    if (!parser.isSet(n.option)) continue;  // the file's value, or the thesis'
    bool ok = false;
    const QString text = parser.value(n.option);
    const double v = text.toDouble(&ok);
    if (!ok || !(v >= n.range.lo && v <= n.range.hi)) {
      return Refusal{"--" + n.option.names().front().toStdString() + " needs a number from " +
                     QString::number(n.range.lo).toStdString() + " to " +
                     QString::number(n.range.hi).toStdString() + ", not '" + text.toStdString() +
                     "'"};
    }
    *n.value = v;
  }
  return std::nullopt;
}

std::optional<Refusal> parseLaunch(const QCommandLineParser& parser, const CommandLine& cl,
                                   Launch& l) {
  double speed = 1.0;
  if (auto r = parseRun(parser, cl, l, &speed)) return r;
  ebba::app::StationWindowOptions& o = l.opts;
  if (auto r = parseModes(parser, cl, o)) return r;
  if (auto r = parseController(parser, cl, o.control)) return r;
  // The last robot, track and operator persist; a screenshot run uses the defaults.
  QSettings settings;
  const bool batch = !l.shot.isEmpty();
  auto remembered = [&](const QCommandLineOption& opt, const char* key, const char* def) {
    if (parser.isSet(opt)) return parser.value(opt).toStdString();
    return batch ? std::string(def) : settings.value(key, def).toString().toStdString();
  };
  o.robot = remembered(cl.robot, "station/robot", "hexapod");
  o.track = remembered(cl.track, "station/track", "flat");
  o.operator_name = parser.isSet(cl.op)
                        ? parser.value(cl.op).toStdString()
                        : settings.value("station/operator", "operator").toString().toStdString();
  o.library = parser.value(cl.library).toStdString();
  o.gl = qEnvironmentVariableIntValue("EBBA_NO_GL") == 0;
  // A screenshot run is a batch job: simulate as fast as possible up to the requested time ...
  o.speed = batch ? 0.0 : speed;
  // ... in the default layout and size, the same on every machine.
  o.restore_layout = !batch;
  l.record = parser.isSet(cl.record);
  l.follow = parser.isSet(cl.follow);
  l.show_map = parser.isSet(cl.showMap);
  l.show_rays = parser.isSet(cl.showRays);
  l.stats = parser.isSet(cl.stats);
  if (parser.isSet(cl.windowSize)) {
    const std::string v = parser.value(cl.windowSize).toStdString();
    if (!ebba::app::parseWindowSize(v, &o.window_width, &o.window_height))
      return Refusal{"--window-size needs WIDTHxHEIGHT in pixels, each " +
                     std::to_string(ebba::app::kMinWindowSide) + " to " +
                     std::to_string(ebba::app::kMaxWindowSide) + " (e.g. 1280x1024), not '" + v +
                     "'"};
  }
  if (parser.isSet(cl.compare)) {
    const QStringList ids = parser.value(cl.compare).split(',');
    for (const QString& id : ids) {
      bool ok = false;
      const qlonglong v = id.trimmed().toLongLong(&ok);
      if (!ok || v < 1) break;
      l.compare.push_back(v);
    }
    if (ids.size() != 2 || l.compare.size() != 2)
      return Refusal{"--compare needs two run ids A,B (ebba kb stats --runs lists them), not '" +
                     parser.value(cl.compare).toStdString() + "'"};
    if (o.library.empty()) return Refusal{"--compare needs --library FILE"};
  }
  return std::nullopt;
}

// SIGTERM and SIGINT close the window through the event loop.
void closeOnSignals(QSocketNotifier& notifier, ebba::app::MainWindow* window) {
  QObject::connect(&notifier, &QSocketNotifier::activated, window, [window] {
    unsigned char c = 0;
    while (::read(g_signal_pipe[0], &c, 1) == 1) {
    }
    static bool closing = false;
    if (closing) return;
    closing = true;
    std::cerr << "ebba-station: " << (c == SIGINT ? "SIGINT" : "SIGTERM") << ": closing\n";
    window->close();
    QApplication::quit();
  });
}

// --quit-after S [--screenshot FILE]: pause at S, grab the window one frame later, quit.
void quitAfter(ebba::app::MainWindow* w, double quit_after, const QString& shot) {
  w->runner().pauseAt(quit_after);
  QObject::connect(w, &ebba::app::MainWindow::refreshed, w, [w, quit_after, shot](double t) {
    if (t + 1e-9 < quit_after || !w->runner().paused()) return;
    static bool done = false;
    if (done) return;
    done = true;
    // One more frame so the view shows the final snapshot, then grab the whole window.
    QTimer::singleShot(100, w, [w, shot] {
      int rc = 0;
      if (!shot.isEmpty()) {
        const QImage img = w->screenshot();
        if (img.isNull() || !img.save(shot, "PNG")) {
          std::cerr << "ebba-station: error: cannot write screenshot " << shot.toStdString()
                    << "\n";
          rc = 1;
        } else {
          std::cout << "screenshot written: " << QFileInfo(shot).absoluteFilePath().toStdString()
                    << "\n";
        }
      }
      QApplication::exit(rc);
    });
  });
}

// --stats: the GUI thread's frame statistics and how the simulation kept up meanwhile.
void printStats(ebba::app::MainWindow& window, double wall_s, double sim_s, double speed) {
  const int frames = window.sceneView()->framesRendered();
  const double render = window.sceneView()->renderSeconds();
  // Frame time percentiles over the last frames (nearest rank), and the 3D view's share of
  // the window's area.
  std::vector<double> ms = window.sceneView()->frameIntervalsMs();
  std::sort(ms.begin(), ms.end());
  auto pct = [&ms](double q) {
    if (ms.empty()) return 0.0;
    const size_t i = static_cast<size_t>(std::ceil(q * static_cast<double>(ms.size()))) - 1;
    return ms[std::min(i, ms.size() - 1)];
  };
  const QSize v = window.sceneView()->size(), w = window.size();
  const double share = w.isEmpty() ? 0.0
                                   : static_cast<double>(v.width()) * v.height() /
                                         (static_cast<double>(w.width()) * w.height());
  const std::string requested =
      speed > 0.0 ? std::to_string(speed) : std::string("null");  // 0: as fast as it can
  // What the walking controller ran with, as ebba's reports name it.
  const std::string controller =
      ebba::app::controllerJson(window.station().options().control).dump();
  // ... and the configurators' options, as ebba run's report names them.
  const std::string configurator =
      ebba::app::configuratorJson(window.session().options().autonomous).dump();
  std::printf(
      "{\"frames\": %d, \"wall_s\": %.3f, \"fps\": %.1f, \"render_ms_per_frame\": %.2f, "
      "\"frame_ms\": {\"p50\": %.2f, \"p95\": %.2f, \"p99\": %.2f, \"max\": %.2f, \"n\": %zu}, "
      "\"sim_time_s\": %.3f, \"real_time_factor\": %.3f, \"real_time_factor_requested\": %s, "
      "\"view_share\": %.3f, \"window\": [%d, %d], \"view\": [%d, %d], \"gl\": %s, "
      "\"controller\": %s, \"configurator\": %s}\n",
      frames, wall_s, frames / std::max(1e-9, wall_s), frames ? 1000.0 * render / frames : 0.0,
      pct(0.5), pct(0.95), pct(0.99), ms.empty() ? 0.0 : ms.back(), ms.size(), sim_s,
      sim_s / std::max(1e-9, wall_s), requested.c_str(), share, w.width(), w.height(), v.width(),
      v.height(), window.sceneView()->hasGl() ? "true" : "false", controller.c_str(),
      configurator.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  // Before anything else, so that a signal during start-up also ends cleanly.
  if (!installTerminationHandlers()) {
    std::perror("ebba-station: error: cannot install the SIGTERM/SIGINT handlers");
    return 1;
  }
  QApplication::setAttribute(Qt::AA_ShareOpenGLContexts);
  QApplication app(argc, argv);
  // QApplication calls setlocale(LC_ALL, "") from LANG: under de_DE the C library's number
  // parsing and printing would use ',' as the decimal point. EBBA's files always use '.', and
  // its parsers are locale-independent (core/number_text.h); numbers in C-library calls of the
  // libraries below (ODE, OSG, SQLite, yaml-cpp) must not change with LANG either, so the
  // numeric category goes back to "C". Messages, dates and text keep the user's locale.
  std::setlocale(LC_NUMERIC, "C");
  QApplication::setApplicationName("ebba-station");
  QApplication::setOrganizationName("EBBA");

  QCommandLineParser parser;
  const CommandLine cl;
  cl.addTo(parser);
  parser.process(app);
  Launch l;
  if (const auto refusal = parseLaunch(parser, cl, l))
    return refuseToStart(refusal->message, refusal->status, l.interactive());

  std::unique_ptr<ebba::app::MainWindow> window;
  try {
    window = std::make_unique<ebba::app::MainWindow>(l.opts);
  } catch (const ebba::InputError& e) {
    return refuseToStart(e.what(), 2, l.interactive());
  } catch (const std::exception& e) {
    return refuseToStart(e.what(), 1, l.interactive());
  }
  if (l.record && !window->canRecord()) {
    // Asked to record and nothing could be stored: the station must not run for nothing.
    return refuseToStart("--record: " + window->libraryError(), 2, l.interactive());
  }
  // The saved size, or 1280x800; never larger than the screen's available area (frame included,
  // which is known once the window is shown).
  window->fitToScreen();
  window->show();
  QTimer::singleShot(0, window.get(), [w = window.get()] { w->fitToScreen(); });
  if (l.record) window->setRecording(true);
  if (!l.compare.empty()) {
    const std::string why = window->compareRuns(l.compare[0], l.compare[1]);
    if (!why.empty()) return refuseToStart("--compare: " + why, 2, l.interactive());
  }
  if (l.follow) window->setFollowPath(true);
  if (l.show_map) window->mapAction()->setChecked(true);
  if (l.show_rays) window->raysAction()->setChecked(true);
  QSocketNotifier signalNotifier(g_signal_pipe[0], QSocketNotifier::Read);
  closeOnSignals(signalNotifier, window.get());
  if (!l.interactive()) quitAfter(window.get(), l.quit_after, l.shot);
  QElapsedTimer wall;
  wall.start();
  const double sim0 = window->station().time();
  const int rc = app.exec();
  if (l.stats)
    printStats(*window, wall.elapsed() / 1000.0, window->station().time() - sim0, l.opts.speed);
  return rc;
}
