/* Sends bigha a map update whose map id has 300 characters from Cyclone DDS (which sends no key hash,
 * so Fast DDS rebuilds the key from the sample: that aborted bighad before its types were bounded).
 *   cyclone_long_key DOMAIN
 * Exits 0 once the daemon's map reader matched and the sample was written. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dds/dds.h"
#include "long_key.h"

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  dds_entity_t pp = dds_create_participant((dds_domainid_t)atoi(argv[1]), NULL, NULL);
  dds_qos_t* part = dds_create_qos();
  const char* partitions[] = {"bigha.pool.default"};
  dds_qset_partition(part, 1, partitions);
  dds_entity_t pub = dds_create_publisher(pp, part, NULL);
  dds_delete_qos(part);
  dds_entity_t topic = dds_create_topic(pp, &bigha_wire_MapUpdate_desc, "bigha/map_update", NULL, NULL);
  dds_qos_t* q = dds_create_qos();
  dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_entity_t w = dds_create_writer(pub, topic, q, NULL);
  dds_delete_qos(q);
  dds_publication_matched_status_t st = {0};
  for (int i = 0; i < 1000 && st.current_count == 0; ++i) {
    dds_get_publication_matched_status(w, &st);
    dds_sleepfor(DDS_MSECS(10));
  }
  if (st.current_count == 0) {
    fprintf(stderr, "cyclone_long_key: the daemon's map reader never matched\n");
    return 1;
  }
  static char id[301];
  memset(id, 'k', 300);
  bigha_wire_MapUpdate m;
  memset(&m, 0, sizeof(m));
  m.map_id = id;
  m.version = 1;
  m.epoch = 1;
  m.resolution_m = 0.1;
  m.width = m.height = 10;
  static uint8_t cells[100];
  memset(cells, 255, sizeof(cells));
  m.traversability._length = m.traversability._maximum = 100;
  m.traversability._buffer = cells;
  const dds_return_t rc = dds_write(w, &m);
  dds_sleepfor(DDS_MSECS(500));  /* let it be delivered (and acknowledged) before leaving */
  printf("cyclone_long_key: wrote a map update with a %zu-character map id: %s\n", strlen(id), dds_strretcode(rc));
  dds_delete(pp);
  return rc < 0 ? 1 : 0;
}
