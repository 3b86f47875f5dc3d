#include <random>

#include <fastdds/dds/publisher/DataWriter.hpp>

#include "bigha/wire/endpoints.hpp"
#include "client_impl.hpp"
#include "wire_messages.hpp"

// The request table: plan() and cancel(), and the answers routed to the request they name.
namespace bigha {

using namespace client_detail;

namespace {

// 128 random bits as 32 hex digits: other peers cannot guess this client's next request id.
std::string random_request_id() {
  static thread_local std::random_device device;
  static constexpr char kHex[] = "0123456789abcdef";
  std::string id;
  for (int word = 0; word < 4; ++word) {
    uint32_t bits = device();
    for (int i = 0; i < 8; ++i, bits >>= 4) id += kHex[bits & 15];
  }
  return id;
}

}  // namespace

// The request an answer names, when it comes from the participant of the daemon asked.
std::shared_ptr<PlanHandle::State> Client::Impl::request_of(const std::string& id, const Info& info) {
  std::shared_ptr<PlanHandle::State> state;
  {
    std::lock_guard lock(mutex);
    auto it = requests.find(id);
    if (it != requests.end()) state = it->second;
  }
  if (state && state->daemon_participant == wire::participant_of(info.publication_handle)) return state;
  ignored.fetch_add(1, std::memory_order_relaxed);
  return nullptr;
}

namespace {
// Records an answer under its request's lock (`record` returns false to drop it), then calls the
// user's callback outside the lock and lets the request complete.
template <class Record, class Notify>
void deliver(PlanHandle::State& state, Record record, Notify notify) {
  {
    std::lock_guard lock(state.mutex);
    if (!record()) return;
    state.answered = true;
  }
  notify();
  std::lock_guard lock(state.mutex);
  state.maybe_complete_locked();
}
}  // namespace

void Client::Impl::on_solution(const wire::PlanSolution& s, const Info& info) {
  auto state = request_of(s.request_id().to_string(), info);
  if (!state) return;
  const Solution solution = from_wire(s);
  deliver(
      *state,
      [&] {
        if (state->done) return false;
        if (solution.reaches_goal) {
          state->outcome.solutions.push_back(solution);
        } else {
          state->outcome.partial = solution;  // never a solution
        }
        return true;
      },
      [&] {
        if (state->on_solution && solution.reaches_goal) state->on_solution(solution);
      });
}

void Client::Impl::on_status(const wire::PlanStatus& s, const Info& info) {
  auto state = request_of(s.request_id().to_string(), info);
  if (!state) return;
  const StatusUpdate update = from_wire(s);
  deliver(
      *state,
      [&] {
        if (state->terminal) return false;
        state->outcome.statuses.push_back(update.status);
        if (is_terminal(update.status)) {
          state->terminal = true;
          state->terminal_at = Clock::now();
          state->outcome.final_status = update;
        }
        return true;
      },
      [&] {
        if (state->on_status) state->on_status(update);
      });
}

void Client::Impl::on_validity(const wire::PathValidity& v, const Info& info) {
  std::shared_ptr<PlanHandle::State> state;
  {
    std::lock_guard lock(mutex);
    auto it = watched.find(v.request_id().to_string());
    if (it != watched.end()) state = it->second;
  }
  if (!state || state->daemon_participant != wire::participant_of(info.publication_handle)) {
    ignored.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  const PathValidity validity = from_wire(v);
  {
    std::lock_guard lock(state->mutex);
    if (state->validities.size() == PlanHandle::State::kMaxValidities) state->validities.pop_front();
    state->validities.push_back(validity);
    ++state->validities_total;
    state->cv.notify_all();
  }
  if (state->on_validity) state->on_validity(validity);
}

PlanHandle Client::plan(PlanRequest request, std::function<void(const Solution&)> on_solution,
                        std::function<void(const StatusUpdate&)> on_status, std::function<void(const PathValidity&)> on_validity) {
  impl_->ensure_planning_endpoints();
  if (request.request_id.empty()) request.request_id = random_request_id();
  const std::string id = request.request_id;
  if (id.size() > BIGHA_MAX_ID_LENGTH || request.map_id.size() > BIGHA_MAX_ID_LENGTH || request.replaces.size() > BIGHA_MAX_ID_LENGTH ||
      request.vehicle.size() > BIGHA_MAX_ID_LENGTH || request.problem.model.size() > BIGHA_MAX_MODEL_LENGTH) {
    throw ClientError("request id, map id, replaces and vehicle must each have at most " + std::to_string(BIGHA_MAX_ID_LENGTH) +
                      " characters, the model at most " + std::to_string(BIGHA_MAX_MODEL_LENGTH));
  }
  if (const std::string field = option_the_wire_cannot_carry(request); !field.empty()) {
    throw ClientError("the daemon cannot take " + field + ": plan in-process (bigha::plan) for it");
  }
  const DaemonDirectory::Seen daemon = impl_->pick_daemon();
  auto state = std::make_shared<PlanHandle::State>();
  state->request_id = id;
  state->daemon = daemon.info.name;
  state->daemon_participant = daemon.participant;
  state->on_solution = std::move(on_solution);
  state->on_validity = std::move(on_validity);
  // A watch ends with any terminal status but SUCCEEDED (the daemon ends it too).
  if (request.watch) {
    state->on_status = [impl = impl_.get(), id, user = std::move(on_status)](const StatusUpdate& u) {
      if (is_terminal(u.status) && u.status != RequestStatus::kSucceeded) {
        std::lock_guard lock(impl->mutex);
        impl->watched.erase(id);
      }
      if (user) user(u);
    };
  } else {
    state->on_status = std::move(on_status);
  }
  state->answer_timeout = seconds(impl_->options.answer_timeout_s);
  state->daemons = impl_->daemons;
  state->outcome.final_status.request_id = id;
  Impl* impl = impl_.get();
  state->on_done = [impl, id] {
    std::lock_guard lock(impl->mutex);
    impl->requests.erase(id);
  };
  {
    std::lock_guard lock(impl_->mutex);
    if (impl_->requests.count(id)) throw ClientError("request id '" + id + "' is still in use by this client");
    impl_->requests[id] = state;
    if (!request.replaces.empty()) impl_->watched.erase(request.replaces);  // replaced: its watch ends
    if (request.watch) impl_->watched[id] = state;
  }
  // The daemon holds its answers until its writers matched this client's readers (docs/WIRE.md);
  // the request itself needs this client's writer to have matched the daemon's reader.
  impl_->wait_for_writer_match(impl_->request_listener.peers, {daemon.participant});
  auto sample = std::make_shared<wire::PlanRequest>(to_wire_request(request, daemon.info.name));
  {
    std::lock_guard lock(state->mutex);
    state->sent = Clock::now();
    state->resend_after = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(impl_->options.resend_after_s));
    state->next_resend = state->sent + state->resend_after;
    state->resend = [impl, sample] { (void)wire::write_sample(impl->request_writer.load(), sample.get()); };
  }
  if (!wire::write_sample(impl_->request_writer.load(), sample.get())) {
    std::lock_guard lock(impl_->mutex);
    impl_->requests.erase(id);
    impl_->watched.erase(id);
    throw ClientError("request " + id + " could not be written to DDS");
  }
  PlanHandle handle;
  handle.state_ = std::move(state);
  return handle;
}

void Client::cancel(const std::string& request_id) {
  impl_->ensure_planning_endpoints();
  {
    std::lock_guard lock(impl_->mutex);
    impl_->watched.erase(request_id);
  }
  wire::PlanCancel sample;
  sample.request_id(request_id);
  if (!wire::write_sample(impl_->cancel_writer, &sample)) throw ClientError("cancel of " + request_id + " could not be written to DDS");
}

}  // namespace bigha
