// The parallel run behind sivia/paver.hpp, which includes it at its end, after PaverOptions and
// sort_boxes (not for direct inclusion): work stealing over the bisection tree with TBB, box and
// evaluation budgets shared in chunks, and the paving put in canonical order from the tasks'
// records without a sort.
#pragma once

#include <oneapi/tbb/concurrent_vector.h>
#include <oneapi/tbb/enumerable_thread_specific.h>
#include <oneapi/tbb/info.h>
#include <oneapi/tbb/task_arena.h>
#include <oneapi/tbb/task_group.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <new>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "setloc/error.hpp"
#include "setloc/fp_environment.hpp"
#include "sivia/box.hpp"
#include "sivia/inclusion_test.hpp"
#include "sivia/lattice.hpp"
#include "sivia/memory.hpp"
#include "sivia/paving.hpp"

namespace setloc::sivia::detail {

// The arena for a given thread count, made on first use and kept for the process (never
// destroyed, so that no arena outlives TBB at exit): making an arena per call and waking its
// workers cost a good part of a small paving (docs/sivia.md). Concurrent pavings with the same
// thread count share it, and with it the cap on their threads.
inline tbb::task_arena& shared_arena(int threads) {
  static auto* mutex = new std::mutex();
  static auto* arenas = new std::map<int, std::unique_ptr<tbb::task_arena>>();
  const std::lock_guard<std::mutex> lock(*mutex);
  std::unique_ptr<tbb::task_arena>& arena = (*arenas)[threads];
  if (!arena) arena = std::make_unique<tbb::task_arena>(threads);
  return *arena;
}

// Cache-line aligned storage from the C++ heap, for the task records in place of TBB's default
// allocator: a run on one thread then never calls into TBB, whose first call starts its
// scheduler and loads its own allocator, a cost a small paving would report as its own
// (docs/sivia.md). The same for the workers of a parallel run, which ETS pads to whole lines.
template <class T>
struct LineAligned {
  using value_type = T;
  static constexpr std::align_val_t kLine{128};  // two lines: adjacent-line prefetch
  LineAligned() = default;
  template <class U>
  LineAligned(const LineAligned<U>&) noexcept {}
  T* allocate(std::size_t n) { return static_cast<T*>(::operator new(n * sizeof(T), kLine)); }
  void deallocate(T* p, std::size_t) noexcept { ::operator delete(p, kLine); }
  friend bool operator==(const LineAligned&, const LineAligned&) { return true; }
};

// The Ctc of a run whose Test is a Separator: process() calls separate() instead of contract()
// and test().
struct Separated {
  template <int N>
  void contract(Box<N>&) const {}
};

template <int N, class Test, class Ctc>
class PaverRun {
 public:
  PaverRun(const Test& test, const Ctc& ctc, const Lattice<N>& lattice, const PaverOptions& o)
      : test_(test), ctc_(ctc), lattice_(lattice), o_(o) {
    // More threads than the cores TBB offers do not run (TBB keeps its workers to them, with a
    // warning on standard error): a request beyond is as many as it offers.
    threads_ = o.threads == 1 ? 1
                              : std::min(o.threads == 0 ? kMaxThreads : o.threads,
                                         tbb::info::default_concurrency());
    threads_ = std::max(threads_, 1);
    const auto max_boxes = static_cast<std::int64_t>(
        std::min<std::size_t>(o.max_boxes, std::numeric_limits<std::int64_t>::max() / 2));
    box_budget_.store(max_boxes - 1);  // the root is held from the start
    const auto max_eval = static_cast<std::int64_t>(
        std::min<std::uint64_t>(o.max_evaluations, std::numeric_limits<std::int64_t>::max()));
    eval_budget_.store(max_eval);
    box_chunk_ = std::clamp<std::int64_t>(max_boxes / (16 * threads_), 1, 256);
    eval_chunk_ = std::clamp<std::int64_t>(max_eval / (16 * threads_), 1, 1024);
  }

  Paving<N> run() {
    const auto start = PaverOptions::Clock::now();
    const PavingBox<N> root{lattice_.initial(), Cell<N>::root()};
    tasks_.grow_by(1);
    const auto count = [&](PaverStats* s) {
      for_each_worker([s](Worker& w) {
        s->boxes_evaluated += w.evaluated;
        s->bisections += w.bisections;
        s->unprocessed += w.unprocessed;
        s->resolution_limited += w.resolution_limited;
        s->max_depth = std::max(s->max_depth, w.max_depth);
      });
      s->threads = threads_;
      s->tasks = tasks_.size();
      s->seconds = std::chrono::duration<double>(PaverOptions::Clock::now() - start).count();
    };
    Paving<N> p;
    try {
      if (threads_ == 1) {
        run_subtree(solo_, root, nullptr, 0);
      } else {
        workers_.emplace();
        shared_arena(threads_).execute([&] {
          tbb::task_group group;
          group.run([&, root] { run_subtree(workers_->local(), root, &group, 0); });
          group.wait();  // after every task has ended, rethrows what one threw
        });
      }
      p.lattice = lattice_;
      assemble(&p);
    } catch (const std::bad_alloc&) {
      PaverStats s;
      count(&s);
      throw PavingOutOfMemory(s);
    } catch (const std::runtime_error& e) {
      if (!thread_start_failed(e)) throw;
      PaverStats s;
      count(&s);
      throw PavingOutOfMemory(s);
    }
    count(&p.stats);
    p.stats.termination = static_cast<Termination>(reason_.load());
    return p;
  }

 private:
  static constexpr int kCheckPeriod = 64;  // boxes between looks at the clock and at idle threads

  // A box waiting on a worker's stack, with its cell's bounds: the walk down the tree has them
  // when it bisects, and Lattice::bounds would give the same bits (neighbouring cells share
  // their faces bit for bit), at about a tenth of a box's cost.
  struct Pending {
    PavingBox<N> item;
    Box<N> cell_box;
  };

  struct Worker {
    std::vector<PavingBox<N>> inner, boundary, outside;
    std::vector<Pending> stack;
    std::uint64_t evaluated = 0, bisections = 0, unprocessed = 0, resolution_limited = 0;
    int max_depth = 0;
    std::int64_t box_credit = 0;   // room reserved for more held boxes
    std::int64_t eval_credit = 0;  // evaluations reserved
    int since_check = 0;
  };

  // What one task emitted: a contiguous run of its worker's lists (a task runs on one thread
  // from start to end), and the subtrees it handed out, in the order it did.
  struct TaskRecord {
    Worker* worker = nullptr;
    std::array<std::size_t, 3> begin{}, end{};
    std::vector<std::uint32_t> children;
  };

  template <class F>
  void for_each_worker(F f) {
    f(solo_);
    if (workers_)
      for (Worker& w : *workers_) f(w);
  }

  static std::array<std::vector<PavingBox<N>>*, 3> lists(Worker& w) {
    return {&w.inner, &w.boundary, &w.outside};
  }

  // The canonical order without sorting. A task emits depth first, so its run is sorted; a
  // subtree it hands out was the bottom of its stack, above all it emitted or will emit, and
  // above the subtrees handed out after it. Hence: the task's run, then its children's subtrees,
  // last handed out first.
  void assemble(Paving<N>* p) {
    std::array<std::vector<PavingBox<N>>*, 3> out = {&p->inner, &p->boundary, &p->outside};
    if (tasks_.size() == 1) {
      const auto from = lists(*tasks_[0].worker);
      for (int kind = 0; kind < 3; ++kind) out[kind]->swap(*from[kind]);
    } else {
      std::vector<std::uint32_t> order;
      std::vector<std::uint32_t> todo = {0};
      while (!todo.empty()) {
        const std::uint32_t t = todo.back();
        todo.pop_back();
        order.push_back(t);
        todo.insert(todo.end(), tasks_[t].children.begin(), tasks_[t].children.end());
      }
      for (int kind = 0; kind < 3; ++kind) {
        std::size_t total = 0;
        for (const TaskRecord& r : tasks_) total += r.end[kind] - r.begin[kind];
        reserve_on_huge_pages(out[kind], total);
        for (std::uint32_t t : order) {
          const TaskRecord& r = tasks_[t];
          const auto& from = *lists(*r.worker)[kind];
          out[kind]->insert(out[kind]->end(), from.begin() + r.begin[kind],
                            from.begin() + r.end[kind]);
        }
      }
      for_each_worker([](Worker& w) {
        for (auto* l : lists(w)) std::vector<PavingBox<N>>().swap(*l);
      });
    }
    sort_boxes(lattice_, &p->outside);  // slabs of one cell come in no particular order
  }

  void request_stop(Termination why) {
    int expected = static_cast<int>(Termination::kComplete);
    reason_.compare_exchange_strong(expected, static_cast<int>(why));
    stop_.store(true, std::memory_order_relaxed);
  }

  // Takes n units from a worker's credit, refilling it from the shared budget in chunks.
  static bool take(std::int64_t* credit, std::atomic<std::int64_t>* budget, std::int64_t chunk,
                   std::int64_t n) {
    if (*credit >= n) {
      *credit -= n;
      return true;
    }
    const std::int64_t want = std::max(chunk, n - *credit);
    std::int64_t avail = budget->load(std::memory_order_relaxed);
    while (avail > 0) {
      const std::int64_t got = std::min(avail, want);
      if (budget->compare_exchange_weak(avail, avail - got, std::memory_order_relaxed)) {
        *credit += got;
        break;
      }
    }
    if (*credit < n) return false;
    *credit -= n;
    return true;
  }

  bool reserve_boxes(Worker& w, int n) {
    if (take(&w.box_credit, &box_budget_, box_chunk_, n)) return true;
    request_stop(Termination::kBoxLimit);
    return false;
  }

  // Appends, growing eightfold (within max_boxes) rather than twofold, on huge pages
  // (memory.hpp): capacity not yet written costs no memory, while every reallocation writes
  // fresh pages, which some virtual machines make dearer than the paving itself.
  void push(std::vector<PavingBox<N>>& out, const Box<N>& x, const Cell<N>& c) {
    if (out.size() == out.capacity())
      reserve_on_huge_pages(
          &out, std::max<std::size_t>(
                    out.size() + 1, std::min<std::size_t>(8 * out.capacity() + 256, o_.max_boxes)));
    out.push_back({x, c});
  }

  void emit(std::vector<PavingBox<N>>& out, Worker& w, const Box<N>& x, const Cell<N>& c,
            int level) {
    push(out, x, c);
    w.max_depth = std::max(w.max_depth, level);
  }

  // What is proven outside X: kept, or dropped (which frees the room it held).
  void drop(Worker& w, const Box<N>& x, const Cell<N>& c) {
    if (o_.keep_outside) {
      push(w.outside, x, c);
    } else {
      ++w.box_credit;
    }
  }

  void run_subtree(Worker& w, const PavingBox<N>& root, tbb::task_group* group,
                   std::uint32_t task) {
    // Every thread that paves, the caller's and TBB's workers alike, without FTZ or DAZ (A3):
    // a worker keeps whatever settings it was started or last left with.
    const GuaranteedFloatingPoint fp;
    TaskRecord& record = tasks_[task];
    record.worker = &w;
    const auto l = lists(w);
    for (int kind = 0; kind < 3; ++kind) record.begin[kind] = l[kind]->size();
    try {
      drain(w, root, group, task);
    } catch (const std::bad_alloc&) {
      // The other tasks see the stop at their next box instead of paving their whole subtrees
      // (still allocating) before the group rethrows this.
      stop_.store(true, std::memory_order_relaxed);
      throw;
    }
    for (int kind = 0; kind < 3; ++kind) record.end[kind] = l[kind]->size();
  }

  void drain(Worker& w, const PavingBox<N>& root, tbb::task_group* group, std::uint32_t task) {
    w.stack.push_back({root, lattice_.box(root.cell)});
    while (!w.stack.empty()) {
      if (stop_.load(std::memory_order_relaxed)) {
        // Top first: the pending boxes in depth-first order, after all that was emitted.
        w.unprocessed += w.stack.size();
        for (auto p = w.stack.rbegin(); p != w.stack.rend(); ++p) w.boundary.push_back(p->item);
        w.stack.clear();
        return;
      }
      if (++w.since_check >= kCheckPeriod) {
        w.since_check = 0;
        if (PaverOptions::Clock::now() >= o_.deadline) {
          request_stop(Termination::kDeadline);
          continue;
        }
        if (o_.stop.stop_requested()) {
          request_stop(Termination::kStopRequested);
          continue;
        }
        if (group != nullptr && w.stack.size() >= 2 &&
            queued_.load(std::memory_order_relaxed) < 2 * threads_)
          spawn(w, group, task);
      }
      const Pending item = w.stack.back();
      w.stack.pop_back();
      if (!take(&w.eval_credit, &eval_budget_, eval_chunk_, 1)) {
        request_stop(Termination::kEvaluationLimit);
        w.stack.push_back(item);
        continue;
      }
      process(w, item);
    }
  }

  // Hands the oldest pending box (the largest subtree) to whichever thread is idle.
  void spawn(Worker& w, tbb::task_group* group, std::uint32_t parent) {
    const PavingBox<N> item = w.stack.front().item;
    w.stack.erase(w.stack.begin());
    const auto child = static_cast<std::uint32_t>(tasks_.grow_by(1) - tasks_.begin());
    tasks_[parent].children.push_back(child);
    queued_.fetch_add(1, std::memory_order_relaxed);
    group->run([this, item, group, child] {
      queued_.fetch_sub(1, std::memory_order_relaxed);
      run_subtree(workers_->local(), item, group, child);
    });
  }

  bool wide_enough_to_contract(const Box<N>& x) const {
    const double w = o_.contract_wider_than * o_.epsilon;
    if (!(w > 0.0)) return true;
    for (int k = 0; k < N; ++k)
      if (x[k].hi() - x[k].lo() > w) return true;
    return false;
  }

  // Contracts x in place; false (x dropped) if nothing of X is left in it.
  bool contract_box(Worker& w, Box<N>& x, const Cell<N>& cell) {
    const Box<N> before = x;
    ctc_.contract(x);
    return settle_contraction(w, before, x, cell, false);
  }

  // What a contraction of `before` into x leaves: false (dropped) if nothing; else x within
  // `before`, and (keep_outside) the slabs it cut off.
  bool settle_contraction(Worker& w, const Box<N>& before, Box<N>& x, const Cell<N>& cell,
                          bool proven_outside) {
    if (!proven_outside && !x.is_empty()) x = intersect(x, before);  // never enlarge a box
    if (proven_outside || x.is_empty()) {
      drop(w, before, cell);
      return false;
    }
    if (o_.keep_outside && !(x == before)) {
      std::array<Box<N>, 2 * N> slabs;
      const int n = box_difference(before, x, slabs.data());
      if (reserve_boxes(w, n))
        for (int i = 0; i < n; ++i) push(w.outside, slabs[i], cell);
    }
    return true;
  }

  // A boundary box leaves contracted in contract mode: one that was too narrow to be contracted
  // on the way down is contracted once here.
  void emit_boundary(Worker& w, Box<N>& x, const Cell<N>& c, int level, bool contracted) {
    if (o_.mode == Mode::kContract && !contracted && !contract_box(w, x, c)) return;
    emit(w.boundary, w, x, c, level);
  }

  void process(Worker& w, const Pending& pending) {
    const PavingBox<N>& item = pending.item;
    ++w.evaluated;
    Box<N> x = item.box;
    constexpr bool kSeparated = std::is_same_v<Ctc, Separated>;
    bool contracted = kSeparated;
    Verdict v;
    if constexpr (kSeparated) {
      v = test_.separate(x);
      if (!settle_contraction(w, item.box, x, item.cell, v == Verdict::kOutside)) return;
    } else {
      contracted = o_.mode == Mode::kContract && wide_enough_to_contract(x);
      if (contracted && !contract_box(w, x, item.cell)) return;
      v = test_.test(x);
      if (v == Verdict::kOutside) {
        drop(w, x, item.cell);
        return;
      }
    }
    // Walk down the tree while x lies in one half of its cell; cut x where it straddles a cut.
    Cell<N> c = item.cell;
    int level = c.level();
    Box<N> cb = pending.cell_box;
    for (;;) {
      if (v == Verdict::kUnknown) {
        bool small = true;
        for (int k = 0; k < N; ++k) small = small && cb[k].hi() - cb[k].lo() <= o_.epsilon;
        if (small) {
          emit_boundary(w, x, c, level, contracted);
          return;
        }
      }
      const int k = lattice_.split_dim(level);
      const double m = k < 0 ? 0.0 : lattice_.cut(k, c.code[k], cb[k]);
      if (k < 0 || !(cb[k].lo() < m && m < cb[k].hi())) {  // the tree ends here
        if (v == Verdict::kInside) {
          emit(w.inner, w, x, c, level);
        } else {
          ++w.resolution_limited;
          emit_boundary(w, x, c, level, contracted);
        }
        return;
      }
      if (x[k].hi() <= m || x[k].lo() >= m) {
        const int side = x[k].hi() <= m ? 0 : 1;
        c = c.child(k, side);
        cb[k] = side == 0 ? Interval(cb[k].lo(), m) : Interval(m, cb[k].hi());
        ++level;
        continue;
      }
      if (v == Verdict::kInside) {
        emit(w.inner, w, x, c, level);
        return;
      }
      if (!reserve_boxes(w, 1)) {
        emit(w.boundary, w, x, c, level);
        return;
      }
      ++w.bisections;
      Pending lower{{x, c.child(k, 0)}, cb};
      Pending upper{{x, c.child(k, 1)}, cb};
      lower.item.box[k] = Interval(x[k].lo(), m);
      upper.item.box[k] = Interval(m, x[k].hi());
      lower.cell_box[k] = Interval(cb[k].lo(), m);
      upper.cell_box[k] = Interval(m, cb[k].hi());
      w.stack.push_back(upper);
      w.stack.push_back(lower);
      return;
    }
  }

  const Test& test_;
  const Ctc& ctc_;
  const Lattice<N>& lattice_;
  const PaverOptions& o_;
  int threads_ = 1;
  std::int64_t box_chunk_ = 1, eval_chunk_ = 1;
  std::atomic<std::int64_t> box_budget_{0};
  std::atomic<std::int64_t> eval_budget_{0};
  std::atomic<bool> stop_{false};
  std::atomic<int> reason_{static_cast<int>(Termination::kComplete)};
  std::atomic<int> queued_{0};
  // A run on one thread has one worker, solo_; a parallel run one per thread that joins it, in
  // workers_, made when the run starts (making an ETS calls into TBB).
  Worker solo_;
  std::optional<tbb::enumerable_thread_specific<Worker, LineAligned<Worker>>> workers_;
  tbb::concurrent_vector<TaskRecord, LineAligned<TaskRecord>> tasks_;
};

template <int N, class Test, class Ctc>
Paving<N> run_paver(const Test& test, const Ctc& ctc, const Box<N>& x0,
                    const PaverOptions& options) {
  if (const std::string why = options.invalid_reason(); !why.empty())
    throw InvalidInput("sivia::PaverOptions", why);
  const Lattice<N> lattice(x0, options.bisection_ratio);
  return PaverRun<N, Test, Ctc>(test, ctc, lattice, options).run();
}

template <int N, class Sep>
Paving<N> run_separated(const Sep& separator, const Box<N>& x0, const PaverOptions& options) {
  return run_paver<N>(separator, Separated{}, x0, options);
}

}  // namespace setloc::sivia::detail
