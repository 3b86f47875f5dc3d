/* A bigha client written against Eclipse Cyclone DDS and nothing but idl/bigha.idl (C types from
 * Cyclone's idlc), as docs/WIRE.md tells a foreign client to do: endpoints in the pool's partition
 * with the DDS default QoS but for reliable answer readers (default liveliness everywhere), the
 * daemon's identity from the participant of its status writer, answers only from that participant.
 *
 *   cyclone_client DOMAIN DAEMON PLANS SX SY STHETA GX GY GTHETA
 *
 * Writes PLANS city requests the moment it sees DAEMON's status and its writer matched DAEMON's
 * request reader (before the daemon's writers can have matched its readers: the race that lost
 * replies), then checks that each request saw ACCEPTED,
 * every solution the terminal status counts (solution 0 and the last, the best, among them: the
 * daemon never coalesces those away, docs/WIRE.md) and one terminal status; publishes a map and waits
 * for the daemon to list it. Prints one line
 *   cyclone: plans=N accepted=N terminal=N complete=N first_and_best=N lost_replies=K foreign_answers=F map=ok|missing
 *            solution0_delay_ms=D (the largest over its plans: solution 0 taken minus found, an upper bound)
 * and exits 0 when nothing was lost and every request ended once, 1 otherwise, 2 when the daemon was
 * never seen. PLANS 0: one request that runs for 60 s, "executing" printed once it runs, then the
 * client waits to be killed (to measure how soon the daemon notices a dead client). */
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bigha.h"
#include "dds/dds.h"

#define MAX_PLANS 200
#define MAX_SOLUTIONS 512

typedef struct {
  char id[65];
  bool accepted, answered, terminal;
  int terminal_count;
  uint32_t solutions_counted, dropped;
  bool seen[MAX_SOLUTIONS];
  uint32_t received;
  /* When the request was written and solution 0 taken (this host's monotonic clock, s); the
     daemon's EXECUTING total_ms (arrival to search start) and solution 0's elapsed_ms. */
  double sent_at, solution0_at, executing_total_ms, solution0_elapsed_ms;
} track_t;

static double now_s(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* The GUID prefix (12 bytes) of the participant of the writer that sent a sample. */
static bool writer_participant(dds_entity_t reader, dds_instance_handle_t handle, uint8_t prefix[12]) {
  dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(reader, handle);
  if (ep == NULL) return false;
  memcpy(prefix, ep->participant_key.v, 12);
  dds_builtintopic_free_endpoint(ep);
  return true;
}

static dds_entity_t reliable_reader(dds_entity_t sub, dds_entity_t topic) {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
  dds_entity_t r = dds_create_reader(sub, topic, q, NULL);
  dds_delete_qos(q);
  return r;
}

static track_t* find(track_t* t, int n, const char* id) {
  for (int i = 0; i < n; ++i) {
    if (strcmp(t[i].id, id) == 0) return &t[i];
  }
  return NULL;
}

int main(int argc, char** argv) {
  if (argc != 10) {
    fprintf(stderr, "usage: %s DOMAIN DAEMON PLANS SX SY STHETA GX GY GTHETA (a kinematic car on the map city)\n", argv[0]);
    return 2;
  }
  static double start[3], goal[3];
  for (int i = 0; i < 3; ++i) {
    start[i] = atof(argv[4 + i]);
    goal[i] = atof(argv[7 + i]);
  }
  const dds_domainid_t domain = (dds_domainid_t)atoi(argv[1]);
  const char* daemon = argv[2];
  int plans = atoi(argv[3]);
  const bool hold = plans == 0;
  if (hold) plans = 1;
  if (plans < 1 || plans > MAX_PLANS) plans = 20;

  dds_entity_t pp = dds_create_participant(domain, NULL, NULL);
  if (pp < 0) {
    fprintf(stderr, "cyclone: no participant: %s\n", dds_strretcode(pp));
    return 2;
  }
  dds_qos_t* part = dds_create_qos();
  const char* partitions[] = {"bigha.pool.default"};
  dds_qset_partition(part, 1, partitions);
  dds_entity_t pub = dds_create_publisher(pp, part, NULL);
  dds_entity_t sub = dds_create_subscriber(pp, part, NULL);
  dds_delete_qos(part);

  dds_entity_t t_req = dds_create_topic(pp, &bigha_wire_PlanRequest_desc, "bigha/plan_request", NULL, NULL);
  dds_entity_t t_map = dds_create_topic(pp, &bigha_wire_MapUpdate_desc, "bigha/map_update", NULL, NULL);
  dds_entity_t t_sol = dds_create_topic(pp, &bigha_wire_PlanSolution_desc, "bigha/plan_solution", NULL, NULL);
  dds_entity_t t_st = dds_create_topic(pp, &bigha_wire_PlanStatus_desc, "bigha/plan_status", NULL, NULL);
  dds_entity_t t_ds = dds_create_topic(pp, &bigha_wire_DaemonStatus_desc, "bigha/daemon_status", NULL, NULL);

  /* Default QoS (reliable writers, automatic liveliness): all a request needs. */
  dds_entity_t w_req = dds_create_writer(pub, t_req, NULL, NULL);
  /* A map writer must be transient local: a late-joining daemon gets the map. */
  dds_qos_t* tl = dds_create_qos();
  dds_qset_durability(tl, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_reliability(tl, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_entity_t w_map = dds_create_writer(pub, t_map, tl, NULL);
  dds_delete_qos(tl);
  dds_entity_t r_sol = reliable_reader(sub, t_sol);
  dds_entity_t r_st = reliable_reader(sub, t_st);
  dds_entity_t r_ds = dds_create_reader(sub, t_ds, NULL, NULL); /* default QoS: sees the next status */
  if (w_req < 0 || w_map < 0 || r_sol < 0 || r_st < 0 || r_ds < 0) {
    fprintf(stderr, "cyclone: cannot create the endpoints\n");
    return 2;
  }

  /* The daemon and its participant, from its status. */
  uint8_t daemon_prefix[12];
  bool found = false;
  const double give_up = now_s() + 30;
  while (!found && now_s() < give_up) {
    void* samples[1] = {NULL};
    dds_sample_info_t info[1];
    int n = dds_take(r_ds, samples, info, 1, 1);
    if (n > 0 && info[0].valid_data) {
      const bigha_wire_DaemonStatus* s = samples[0];
      if (strcmp(s->daemon, daemon) == 0) found = writer_participant(r_ds, info[0].publication_handle, daemon_prefix);
    }
    if (n > 0) dds_return_loan(r_ds, samples, n);
    if (!found) dds_sleepfor(DDS_MSECS(2));
  }
  if (!found) {
    fprintf(stderr, "cyclone: daemon '%s' never seen\n", daemon);
    return 2;
  }

  /* A request reaches only the readers its writer matched when it is written: wait (bounded) until
     the daemon's plan_request reader is one of them (docs/WIRE.md; a fake status has none). */
  bool reader_matched = false;
  while (!reader_matched && now_s() < give_up) {
    dds_instance_handle_t handles[16];
    const dds_return_t n = dds_get_matched_subscriptions(w_req, handles, 16);
    for (dds_return_t k = 0; k < n && k < 16 && !reader_matched; ++k) {
      dds_builtintopic_endpoint_t* ep = dds_get_matched_subscription_data(w_req, handles[k]);
      if (ep == NULL) continue;
      reader_matched = memcmp(ep->participant_key.v, daemon_prefix, 12) == 0;
      dds_builtintopic_free_endpoint(ep);
    }
    if (!reader_matched) dds_sleepfor(DDS_MSECS(1));
  }
  if (!reader_matched) {
    fprintf(stderr, "cyclone: daemon '%s' has no plan_request reader matched to this client\n", daemon);
    return 2;
  }

  /* At once: PLANS requests, before anything else. */
  static track_t tracks[MAX_PLANS];
  for (int i = 0; i < plans; ++i) {
    bigha_wire_PlanRequest r;
    memset(&r, 0, sizeof(r));
    snprintf(r.request_id, sizeof(r.request_id), "cyclone-%ld-%d", (long)time(NULL), i);
    snprintf(tracks[i].id, sizeof(tracks[i].id), "%s", r.request_id);
    snprintf(r.target_daemon, sizeof(r.target_daemon), "%s", daemon);
    snprintf(r.model, sizeof(r.model), "kinematic_car");
    snprintf(r.map_id, sizeof(r.map_id), "city");
    r.start._length = r.start._maximum = 3;
    r.start._buffer = start;
    r.goal._length = r.goal._maximum = 3;
    r.goal._buffer = goal;
    r.tolerance.along_track_m = 1.0;
    r.tolerance.cross_track_m = 0.5;
    r.tolerance.heading_rad = 0.3;
    r.tolerance.speed_mps = 1e9;
    r.budget.max_expansions_per_direction = hold ? 5000000 : 3000;
    if (hold) {  /* a goal no search reaches exactly: it runs to its deadline */
      r.tolerance.along_track_m = r.tolerance.cross_track_m = r.tolerance.heading_rad = 1e-6;
      r.budget.deadline_ms = 60000;
    }
    /* hold: forward only; a backward search starts at the goal itself and would reach it */
    r.options.planner = hold ? bigha_wire_PLANNER_FORWARD : bigha_wire_PLANNER_BIDIRECTIONAL;  /* schedule 0: the daemon's choice */
    r.options.hysteresis = -1;
    tracks[i].sent_at = now_s();
    tracks[i].executing_total_ms = -1;
    if (dds_write(w_req, &r) < 0) fprintf(stderr, "cyclone: request %d not written\n", i);
  }

  /* Every answer, from the daemon's participant only. */
  int done = 0, foreign = 0;
  double all_ended_at = 0;
  const double deadline = now_s() + 60;
  while (done < plans && now_s() < deadline) {
    void* samples[16] = {NULL};
    dds_sample_info_t info[16];
    int n = dds_take(r_st, samples, info, 16, 16);
    for (int k = 0; k < n; ++k) {
      if (!info[k].valid_data) continue;
      uint8_t prefix[12];
      if (!writer_participant(r_st, info[k].publication_handle, prefix) || memcmp(prefix, daemon_prefix, 12) != 0) {
        ++foreign;
        continue;
      }
      const bigha_wire_PlanStatus* s = samples[k];
      track_t* t = find(tracks, plans, s->request_id);
      if (t == NULL) continue;
      if (s->status == bigha_wire_ACCEPTED) t->accepted = true;
      if (s->status == bigha_wire_EXECUTING) t->executing_total_ms = s->statistics.total_ms;
      if (hold && s->status == bigha_wire_EXECUTING) {
        printf("executing\n");
        fflush(stdout);
        for (;;) dds_sleepfor(DDS_SECS(1));
      }
      t->answered = true;
      if (s->status != bigha_wire_ACCEPTED && s->status != bigha_wire_EXECUTING) {
        if (++t->terminal_count == 1) {
          t->terminal = true;
          t->solutions_counted = s->statistics.solutions;
          t->dropped = s->statistics.solutions_dropped;
        }
      }
    }
    if (n > 0) dds_return_loan(r_st, samples, n);
    n = dds_take(r_sol, samples, info, 16, 16);
    for (int k = 0; k < n; ++k) {
      if (!info[k].valid_data) continue;
      uint8_t prefix[12];
      if (!writer_participant(r_sol, info[k].publication_handle, prefix) || memcmp(prefix, daemon_prefix, 12) != 0) {
        ++foreign;
        continue;
      }
      const bigha_wire_PlanSolution* s = samples[k];
      track_t* t = find(tracks, plans, s->request_id);
      if (t == NULL || s->sequence_number >= MAX_SOLUTIONS) continue;
      if (!t->seen[s->sequence_number]) ++t->received;
      if (s->sequence_number == 0 && !t->seen[0]) {
        t->solution0_at = now_s();
        t->solution0_elapsed_ms = s->elapsed_ms;
      }
      t->seen[s->sequence_number] = true;
    }
    if (n > 0) dds_return_loan(r_sol, samples, n);
    done = 0;
    int ended = 0;
    for (int i = 0; i < plans; ++i) {
      const track_t* t = &tracks[i];
      done += t->terminal && t->received + t->dropped >= t->solutions_counted;
      ended += t->terminal;
    }
    /* Solutions travel on their own topic and may trail the terminal status a little; 3 s after
       the last terminal status, what has not come is lost. */
    if (ended == plans && all_ended_at == 0) all_ended_at = now_s();
    if (all_ended_at != 0 && now_s() > all_ended_at + 3) break;
    if (done < plans) dds_sleepfor(DDS_MSECS(2));
  }
  int accepted = 0, terminal = 0, complete = 0, first_and_best = 0, lost = 0;
  /* Solution 0's delivery: taken minus found (sent + total_ms + elapsed_ms; the request's own trip
     and this loop's 2 ms polling included: an upper bound); -1 when unknown. */
  double solution0_delay_ms = -1;
  for (int i = 0; i < plans; ++i) {
    const track_t* t = &tracks[i];
    accepted += t->accepted;
    terminal += t->terminal_count == 1;
    const bool all = t->terminal && t->received + t->dropped == t->solutions_counted;
    complete += all;
    const uint32_t n = t->solutions_counted;
    first_and_best += t->terminal && (n == 0 || (n <= MAX_SOLUTIONS && t->seen[0] && t->seen[n - 1]));
    if (t->seen[0] && t->executing_total_ms >= 0) {
      const double d = 1000.0 * (t->solution0_at - t->sent_at) - (t->executing_total_ms + t->solution0_elapsed_ms);
      if (d > solution0_delay_ms) solution0_delay_ms = d;
    }
    /* A lost reply: a request with no first status (ACCEPTED, or a REJECTED), or a solution the
       terminal status counts that never arrived. */
    lost += !t->answered + (t->terminal ? (int)(t->solutions_counted - t->dropped - t->received) : 0);
  }

  /* A map (200 x 200 with elevation), then wait until the daemon lists it. */
  bigha_wire_MapUpdate m;
  memset(&m, 0, sizeof(m));
  snprintf(m.map_id, sizeof(m.map_id), "cyclone-yard");
  m.epoch = 1;
  m.version = 1;
  m.kind = bigha_wire_MAP_FULL;
  m.resolution_m = 0.1;
  m.width = m.height = 200;
  static uint8_t cells[200 * 200];
  static float heights[200 * 200];
  memset(cells, 255, sizeof(cells));
  m.traversability._length = m.traversability._maximum = 200 * 200;
  m.traversability._buffer = cells;
  m.elevation_m._length = m.elevation_m._maximum = 200 * 200;
  m.elevation_m._buffer = heights;
  dds_write(w_map, &m);
  bool map_listed = false;
  const double map_deadline = now_s() + 20;
  while (!map_listed && now_s() < map_deadline) {
    void* samples[4] = {NULL};
    dds_sample_info_t info[4];
    int n = dds_take(r_ds, samples, info, 4, 4);
    for (int k = 0; k < n; ++k) {
      if (!info[k].valid_data) continue;
      const bigha_wire_DaemonStatus* s = samples[k];
      for (uint32_t j = 0; j < s->maps._length; ++j) map_listed |= strcmp(s->maps._buffer[j].map_id, "cyclone-yard") == 0;
    }
    if (n > 0) dds_return_loan(r_ds, samples, n);
    if (!map_listed) dds_sleepfor(DDS_MSECS(20));
  }

  printf("cyclone: plans=%d accepted=%d terminal=%d complete=%d first_and_best=%d lost_replies=%d foreign_answers=%d "
         "map=%s solution0_delay_ms=%.1f\n",
         plans, accepted, terminal, complete, first_and_best, lost, foreign, map_listed ? "ok" : "missing",
         solution0_delay_ms);
  dds_delete(pp);
  return lost == 0 && terminal == plans && complete == plans && first_and_best == plans && map_listed ? 0 : 1;
}
