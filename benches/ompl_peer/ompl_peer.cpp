// One OMPL planner run on a freefloat world, for `freefloat bench planners --peers ompl`.
//
//   ompl_peer WORLD PLANNER SEED [--time-limit S] [--max-iterations N] [--range M]
//
// prints one JSON object on stdout (fields: python/freefloat/ompl_peer.py). One process
// per run, so that OMPL's process-wide seed (RNG::setSeed, settable once) makes every run depend
// on its own seed only. The planner's time is measured around solve() alone: setup() runs
// before the clock starts and the path is read after it stops. The termination condition is a
// plain function evaluated in the planner's thread (no monitoring thread to join). A short
// discarded warm-up run precedes the timed one (see main).
#include "world.hpp"

#include <ompl/config.h>
#include <ompl/base/PlannerData.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/LazyRRT.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

namespace ob = ompl::base;
namespace og = ompl::geometric;
using Clock = std::chrono::steady_clock;

namespace {

peer::Vec2 point_of(const ob::State *s) {
    const auto *v = s->as<ob::RealVectorStateSpace::StateType>();
    return {v->values[0], v->values[1]};
}

// The exact motion test: a segment is valid when the closed segment touches nothing.
class ExactMotionValidator : public ob::MotionValidator {
public:
    ExactMotionValidator(const ob::SpaceInformationPtr &si, const peer::World &world)
        : ob::MotionValidator(si), world_(world) {}

    bool checkMotion(const ob::State *s1, const ob::State *s2) const override {
        const bool ok = world_.segment_valid(point_of(s1), point_of(s2));
        (ok ? valid_ : invalid_)++;
        return ok;
    }

    // The last valid point, by bisection on the exact test of the prefix (no OMPL planner run
    // here calls this overload; it is implemented for completeness, never sampled).
    bool checkMotion(const ob::State *s1, const ob::State *s2, std::pair<ob::State *, double> &last) const override {
        if (checkMotion(s1, s2)) return true;
        const peer::Vec2 a = point_of(s1), b = point_of(s2);
        double lo = 0.0, hi = 1.0;
        for (int i = 0; i < 60; ++i) {
            const double mid = 0.5 * (lo + hi);
            const peer::Vec2 m{a.x + mid * (b.x - a.x), a.y + mid * (b.y - a.y)};
            (world_.segment_valid(a, m) ? lo : hi) = mid;
        }
        if (last.first != nullptr) si_->getStateSpace()->interpolate(s1, s2, lo, last.first);
        last.second = lo;
        return false;
    }

private:
    const peer::World &world_;
};

struct Options {
    std::string world_file, planner;
    unsigned long seed = 0;
    double time_limit = std::numeric_limits<double>::infinity();
    unsigned long long max_iterations = 0;  // 0: no iteration limit
    double range = 0.0;                     // 0: OMPL's default
};

[[noreturn]] void usage(const std::string &why) {
    std::cerr << "ompl_peer: " << why
              << "\nusage: ompl_peer WORLD PLANNER SEED [--time-limit S] [--max-iterations N] [--range M]"
                 "\nplanners: RRT RRTConnect LazyRRT RRTstar InformedRRTstar BITstar\n";
    std::exit(2);
}

double parse_positive(const std::string &flag, const std::string &text) {
    try {
        std::size_t used = 0;
        const double v = std::stod(text, &used);
        if (used == text.size() && std::isfinite(v) && v > 0.0) return v;
    } catch (const std::exception &) {
    }
    usage("invalid value for `" + flag + "`: `" + text + "`; allowed: a finite number > 0");
}

Options parse(int argc, char **argv) {
    if (argc < 4) usage("expected WORLD PLANNER SEED");
    Options o;
    o.world_file = argv[1];
    o.planner = argv[2];
    const std::string seed = argv[3];
    if (seed.empty() || seed.find_first_not_of("0123456789") != std::string::npos || seed.size() > 10 ||
        std::stoull(seed) > 4294967294ULL)
        usage("invalid value for `SEED`: `" + seed + "`; allowed: an integer from 0 to 4294967294");
    o.seed = std::stoul(seed);
    for (int i = 4; i < argc; i += 2) {
        const std::string flag = argv[i];
        if (i + 1 >= argc) usage("`" + flag + "` needs a value");
        const std::string value = argv[i + 1];
        if (flag == "--time-limit") o.time_limit = parse_positive(flag, value);
        else if (flag == "--max-iterations") {
            const double n = parse_positive(flag, value);
            if (n != std::floor(n) || n > 1e15) usage("invalid value for `--max-iterations`: `" + value + "`; allowed: an integer from 1 to 10^15");
            o.max_iterations = static_cast<unsigned long long>(n);
        } else if (flag == "--range") o.range = parse_positive(flag, value);
        else usage("unknown option `" + flag + "`");
    }
    if (!std::isfinite(o.time_limit) && o.max_iterations == 0) usage("set --time-limit or --max-iterations so that the run ends");
    return o;
}

ob::PlannerPtr make_planner(const std::string &name, const ob::SpaceInformationPtr &si, double range) {
    if (name == "RRT") { auto p = std::make_shared<og::RRT>(si); if (range > 0) p->setRange(range); return p; }
    if (name == "RRTConnect") { auto p = std::make_shared<og::RRTConnect>(si); if (range > 0) p->setRange(range); return p; }
    if (name == "LazyRRT") { auto p = std::make_shared<og::LazyRRT>(si); if (range > 0) p->setRange(range); return p; }
    if (name == "RRTstar") { auto p = std::make_shared<og::RRTstar>(si); if (range > 0) p->setRange(range); return p; }
    if (name == "InformedRRTstar") { auto p = std::make_shared<og::InformedRRTstar>(si); if (range > 0) p->setRange(range); return p; }
    // A batch planner (no range), k-nearest by default; OMPL reserves the name BITstar for its
    // r-disc version, so the default one is named kBITstar.
    if (name == "BITstar") return std::make_shared<og::BITstar>(si, "kBITstar");
    usage("unknown planner `" + name + "`");
}

// Anytime planners keep improving until the limit; the others return at their first solution.
bool anytime(const std::string &name) { return name == "RRTstar" || name == "InformedRRTstar" || name == "BITstar"; }

const char *status_name(ob::PlannerStatus::StatusType s) {
    switch (s) {
        case ob::PlannerStatus::EXACT_SOLUTION: return "exact";
        case ob::PlannerStatus::APPROXIMATE_SOLUTION: return "approximate";
        case ob::PlannerStatus::TIMEOUT: return "timeout";
        case ob::PlannerStatus::INVALID_START: return "invalid_start";
        case ob::PlannerStatus::INVALID_GOAL: return "invalid_goal";
        default: return "crash";
    }
}

std::string num(double v) {
    if (!std::isfinite(v)) return "null";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
}

}  // namespace

int main(int argc, char **argv) {
    const Options opt = parse(argc, argv);
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);  // warnings and errors go to stderr, stdout is the result
    // Before any RNG exists. OMPL refuses seed 0 (it would use 1, making seeds 0 and 1 the same
    // run), so freefloat's seed s is OMPL's seed s + 1.
    ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(opt.seed + 1));
    peer::World world;
    try {
        std::ifstream in(opt.world_file);
        if (!in) throw std::runtime_error("cannot read `" + opt.world_file + "`");
        world = peer::read_world(in);
    } catch (const std::exception &e) {
        std::cerr << "ompl_peer: " << e.what() << "\n";
        return 2;
    }

    auto space = std::make_shared<ob::RealVectorStateSpace>(2);
    ob::RealVectorBounds bounds(2);
    bounds.setLow(0, world.bounds_min.x); bounds.setHigh(0, world.bounds_max.x);
    bounds.setLow(1, world.bounds_min.y); bounds.setHigh(1, world.bounds_max.y);
    space->setBounds(bounds);
    auto si = std::make_shared<ob::SpaceInformation>(space);
    unsigned long long state_checks = 0;
    si->setStateValidityChecker([&](const ob::State *s) { ++state_checks; return world.point_valid(point_of(s)); });
    auto validator = std::make_shared<ExactMotionValidator>(si, world);
    si->setMotionValidator(validator);
    si->setup();

    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    ob::ScopedState<> start(space), goal(space);
    start[0] = world.start.x; start[1] = world.start.y;
    goal[0] = world.goal.x; goal[1] = world.goal.y;
    pdef->addStartState(start);
    auto goal_region = std::make_shared<ob::GoalState>(si);
    goal_region->setState(goal);
    goal_region->setThreshold(world.goal_tolerance);  // satisfied within the tolerance, as freefloat's goal disc
    pdef->setGoal(goal_region);
    pdef->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));

    // Every improvement of an anytime planner: (time s, iteration, length m).
    unsigned long long iterations = 0;
    Clock::time_point t0;
    std::vector<std::array<double, 3>> trace;
    pdef->setIntermediateSolutionCallback([&](const ob::Planner *, const std::vector<const ob::State *> &, const ob::Cost &c) {
        const double t = std::chrono::duration<double>(Clock::now() - t0).count();
        if (trace.empty() || c.value() < trace.back()[2]) trace.push_back({t, static_cast<double>(iterations), c.value()});
    });

    // Warm-up: a short run of the same planner on the same problem, discarded, so that the timed
    // run does not pay for what a fresh process does once (first touches of OMPL's code pages,
    // the allocator's first growth) — freefloat's runs share one warm process. It draws from the
    // seeded RNGs too, so the timed run still depends on the seed alone.
    {
        auto warm_pdef = std::make_shared<ob::ProblemDefinition>(si);
        warm_pdef->addStartState(start);
        warm_pdef->setGoal(goal_region);
        warm_pdef->setOptimizationObjective(pdef->getOptimizationObjective());
        ob::PlannerPtr warm = make_planner(opt.planner, si, opt.range);
        warm->setProblemDefinition(warm_pdef);
        warm->setup();
        unsigned int n = 0;
        warm->solve(ob::PlannerTerminationCondition([&n]() { return ++n > 200; }));
    }
    state_checks = 0;
    validator->resetMotionCounter();

    ob::PlannerPtr planner = make_planner(opt.planner, si, opt.range);
    planner->setProblemDefinition(pdef);
    planner->setup();

    // Evaluated once per planner iteration (each planner's main loop tests it once per sample),
    // so its count is the iteration count.
    Clock::time_point deadline;
    const bool timed = std::isfinite(opt.time_limit);
    ob::PlannerTerminationCondition ptc([&]() {
        ++iterations;
        if (opt.max_iterations != 0 && iterations > opt.max_iterations) return true;
        return timed && Clock::now() >= deadline;
    });

    t0 = Clock::now();
    if (timed) deadline = t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(opt.time_limit));
    const ob::PlannerStatus status = planner->solve(ptc);
    const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
    // The last evaluation that stopped the loop is not an iteration.
    const unsigned long long done = iterations > 0 ? iterations - 1 : 0;

    const auto type = static_cast<ob::PlannerStatus::StatusType>(status);
    std::vector<peer::Vec2> path;
    double length = std::numeric_limits<double>::quiet_NaN();
    if (type == ob::PlannerStatus::EXACT_SOLUTION || type == ob::PlannerStatus::APPROXIMATE_SOLUTION) {
        auto *geometric = pdef->getSolutionPath()->as<og::PathGeometric>();
        for (std::size_t i = 0; i < geometric->getStateCount(); ++i) path.push_back(point_of(geometric->getState(i)));
        length = geometric->length();
    }
    // The non-anytime planners' first solution is their solution.
    if (!anytime(opt.planner) && type == ob::PlannerStatus::EXACT_SOLUTION) trace.push_back({elapsed, static_cast<double>(done), length});
    ob::PlannerData data(si);
    planner->getPlannerData(data);

    std::cout << "{\"planner\": \"" << opt.planner << "\", \"seed\": " << opt.seed << ", \"status\": \"" << status_name(type)
              << "\", \"time\": " << num(elapsed) << ", \"iterations\": " << done
              << ", \"graph_states\": " << data.numVertices() << ", \"graph_motions\": " << data.numEdges()
              << ", \"solution_length\": " << num(length) << ", \"state_validity_checks\": " << state_checks
              << ", \"motion_validity_checks\": " << validator->getValidMotionCount() + validator->getInvalidMotionCount()
              << ", \"ompl_version\": \"" << OMPL_MAJOR_VERSION << "." << OMPL_MINOR_VERSION << "." << OMPL_PATCH_VERSION
              << "\", \"path\": [";
    for (std::size_t i = 0; i < path.size(); ++i) std::cout << (i ? ", " : "") << "[" << num(path[i].x) << ", " << num(path[i].y) << "]";
    std::cout << "], \"best_cost_trace\": [";
    for (std::size_t i = 0; i < trace.size(); ++i)
        std::cout << (i ? ", " : "") << "[" << num(trace[i][0]) << ", " << num(trace[i][1]) << ", " << num(trace[i][2]) << "]";
    std::cout << "]}" << std::endl;
    return 0;
}
