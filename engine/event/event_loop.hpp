// The event loop the three event-driven engines share (EdmdSystem, the hard
// spheres; EdmdDeposit, beads falling onto a static bed; LsPacking, spheres
// growing to jamming): each bead's one next event, predicted from its flight
// and kept in the calendar (event/calendar.hpp), is a collision with a
// partner or a crossing of a cell face; when due, the event is processed and
// the beads it changed are predicted afresh.
//
// A prediction of a collision holds while its partner keeps its course: every
// bead counts its collisions, and a prediction made against a partner whose
// count has moved since is stale when due; the bead is then predicted
// afresh, with no event (the single-event scheme, Smallenburg, Eur. Phys. J.
// E 45, 22 (2022)).
//
// EventLoop<Engine> holds that bookkeeping and the dispatch; the engine
// (derived from it, and a friend of it) gives the physics:
//   advance(i)              bead i's stored state brought to the present;
//   search(i, axis, layer)  the earliest contact of bead i (at the present)
//                           with the beads of the cells around it, or (axis
//                           >= 0) of their one layer at `layer` along `axis`,
//                           kept with keep_earliest;
//   predict_crossing(i)     pred_[i].crossing, axis and dir;
//   cross(i)                the crossing due (or, axis < 0, an engine's own
//                           event: a wall, the floor);
//   collide(i, j)           the collision due;
//   counters_.stale         a count of the stale predictions met.
// An engine may hide predict(i) with its own.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "event/calendar.hpp"

namespace granseg {

struct EventPrediction {
  double collision = EventCalendar::never;  // time of the next contact found
  double crossing = EventCalendar::never;   // time of the next cell crossing (or, axis < 0, an engine's own event)
  std::uint32_t partner = 0;
  std::uint32_t partner_counter = 0;  // partner's collision count when predicted
  int axis = 0;                       // crossing: which axis, which way (+1 up, -1 down)
  int dir = 0;
};

// The earliest contact a search has found so far, starting from the one in
// hand (best: its time from the present).
struct EarliestContact {
  double best;
  std::uint32_t partner = 0;
  bool found = false;
  void offer(double s, std::uint32_t j) {
    if (s < best) best = s, partner = j, found = true;
  }
};

template <class Engine>
class EventLoop {
 protected:
  using Prediction = EventPrediction;

  double now_ = 0;
  std::vector<std::uint32_t> counter_;  // collisions per bead, to spot stale predictions
  std::vector<Prediction> pred_;
  EventCalendar calendar_;

  // n beads, none predicted yet.
  void reset_events(std::size_t n) {
    counter_.assign(n, 0);
    pred_.assign(n, Prediction{});
    calendar_.reset(n);
  }

  void schedule(std::uint32_t i) { calendar_.schedule(i, std::min(pred_[i].collision, pred_[i].crossing)); }

  // The contact in hand is still exact: there is one, and its partner has
  // kept its course since it was predicted.
  bool contact_holds(const Prediction& P) const {
    return P.collision < EventCalendar::never && counter_[P.partner] == P.partner_counter;
  }

  EarliestContact earliest_in_hand(std::uint32_t i) const { return {pred_[i].collision - now_}; }
  void keep_earliest(std::uint32_t i, const EarliestContact& c) {
    if (!c.found) return;
    Prediction& P = pred_[i];
    P.collision = now_ + c.best;
    P.partner = c.partner;
    P.partner_counter = counter_[c.partner];
  }

  // Everything afresh for bead i, already advanced to the present.
  void predict(std::uint32_t i) {
    pred_[i].collision = EventCalendar::never;
    engine().search(i, -1, 0);
    engine().predict_crossing(i);
    schedule(i);
  }

  // After bead i crossed a face along `axis` (moving `dir`): the contact in
  // hand holds if its partner kept its course, and the cells left behind are
  // farther than a contact distance, so only the newly adjacent layer can
  // hold an earlier one; otherwise every cell around is searched.
  void search_after_crossing(std::uint32_t i, int axis, int dir) {
    Prediction& P = pred_[i];
    if (contact_holds(P)) {
      engine().search(i, axis, dir);
    } else {
      P.collision = EventCalendar::never;
      engine().search(i, -1, 0);
    }
  }

  // The event due.
  void step() {
    const std::uint32_t i = calendar_.next();
    now_ = calendar_.next_time();
    const Prediction& P = pred_[i];
    if (P.crossing <= P.collision) {
      engine().cross(i);
    } else if (counter_[P.partner] != P.partner_counter) {
      ++engine().counters_.stale;
      engine().advance(i);
      engine().predict(i);
    } else {
      engine().collide(i, P.partner);
    }
  }

  // Every event due up to t_end; the engine is then at t_end.
  void run_events_until(double t_end) {
    while (calendar_.next_time() <= t_end) step();
    now_ = std::max(now_, t_end);
  }

 private:
  Engine& engine() { return static_cast<Engine&>(*this); }
};

}  // namespace granseg
