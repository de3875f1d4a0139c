#include "servoscope/check/states.hpp"

#include <cstdlib>

namespace servoscope {

void StateTracker::change(Tick t, int state) {
  if (!h_.empty() && h_.back().second == state) return;
  h_.emplace_back(t, state);
}

int StateTracker::at(Tick t) const {
  int s = 0;
  for (auto& [when, st] : h_) {
    if (when > t) break;
    s = st;
  }
  return s;
}

Tick StateTracker::since(Tick t) const {
  Tick s = kNever;
  for (auto& [when, st] : h_) {
    if (when > t) break;
    s = when;
  }
  return s;
}

bool StateTracker::changed_within(Tick a, Tick b) const {
  for (auto& [when, st] : h_)
    if (when > a && when <= b) return true;
  return false;
}

void StateTracker::forget_before(Tick t) {
  // keep the change in force at t
  while (h_.size() >= 2 && h_[1].first <= t) h_.pop_front();
}

StateChecker::StateChecker(const Spec& spec, Timescale ts, ViolationLog& log) : spec_(spec), log_(log) {
  for (auto& st : spec.states)
    windows_[static_cast<std::size_t>(st.id)] = Window{ts.ceil_ticks(st.lo()), ts.floor_ticks(st.hi())};
  const Femtos frame = spec.has_period ? spec.period_nominal : femtos_from_seconds(20e-3);
  latency_fs_ = frame * spec.latency_periods;
  latency_ = ts.floor_ticks(latency_fs_);
}

void StateChecker::close_latency(Tick now) {
  if (change_at_ == StateTracker::kNever || change_met_) return;
  const auto& w = windows_[static_cast<std::size_t>(change_state_)];
  if (w && now - change_at_ >= latency_)
    log_.add({Rule::state_latency, change_at_, now - change_at_, latency_fs_, '>', change_line_, change_state_});
  change_met_ = true;
}

int StateChecker::on_pulse(const Pulse& p, const StateTracker* logged, const StateTracker* expected) {
  const Tick w = p.width();
  if (!logged) {  // inferred: the window that holds the width, nearest centre first
    int best = -1;
    Tick best_d = 0;
    for (int s = 1; s <= 12; ++s) {
      const auto& win = windows_[static_cast<std::size_t>(s)];
      if (!win || w < win->lo || w > win->hi) continue;
      const Tick d = std::llabs(2 * w - (win->lo + win->hi));
      if (best < 0 || d < best_d) best = s, best_d = d;
    }
    if (best < 0) log_.add({Rule::state_width, p.rise, w, 0, '!', p.line, -1});
    else widths_[static_cast<std::size_t>(best)].add(w);
    return best;
  }

  const int s = logged->at(p.rise);
  const Tick since = logged->since(p.rise);
  if (since != change_at_) {  // a new state since the last pulse
    close_latency(since);
    change_at_ = since;
    change_state_ = s;
    change_met_ = since == StateTracker::kNever || !windows_[static_cast<std::size_t>(s)];
    change_line_ = p.line;
  }
  const bool in_window = since != StateTracker::kNever && p.rise < since + latency_;
  const bool in_progress = logged->changed_within(p.rise, p.fall);
  const bool judged = !windows_[static_cast<std::size_t>(s)] || (!in_window && !in_progress);
  (judged ? widths_ : settling_)[static_cast<std::size_t>(s)].add(w);
  if (const auto& win = windows_[static_cast<std::size_t>(s)]) {
    const bool fits = w >= win->lo && w <= win->hi;
    if (in_window) {
      change_met_ = change_met_ || fits;
    } else {
      close_latency(p.rise);
      if (!fits && !in_progress) {
        const StateSpec& st = *spec_.state(s);
        log_.add({Rule::state_width, p.rise, w, w < win->lo ? st.lo() : st.hi(), w < win->lo ? '<' : '>', p.line, s});
      }
    }
  }
  if (expected) {
    const int e = expected->at(p.rise);
    const Tick esince = expected->since(p.rise);
    const bool settled = esince == StateTracker::kNever || p.rise >= esince + latency_;
    if (settled && !in_window) {
      if (e != s && !disagreeing_) log_.add({Rule::para_state, p.rise, 0, 0, '!', p.line, s, e});
      disagreeing_ = e != s;
    }
  }
  return s;
}

void StateChecker::end(Tick end) { close_latency(end); }

}  // namespace servoscope
