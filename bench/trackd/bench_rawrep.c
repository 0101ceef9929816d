/* Raw reports at scale (issue 20, docs/trackd.md "Several gateways"): N people at 1 packet/s,
 * each packet heard by A APs spread over G gateways, for S simulated seconds. Prints what the
 * edges encode and what a tracker decodes (rawrep.h, with the MQTT source's per-report work:
 * shard filter, cross-gateway duplicate filter, the gateway's clock mapping): CPU per report
 * and the share of one core at real time, plus messages and bytes per second through the
 * broker. The aggregation and tracking behind it are bench_trackd_scale's.
 * With --publish PORT the messages also go, paced at real time, to a broker on 127.0.0.1:PORT
 * (topic trackd/raw/<gateway>), for measuring a tracking trackd subscribed to them.
 *   bench_rawrep [--people N] [--aps A] [--gateways G] [--seconds S] [--shards K] [--publish PORT] */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <mosquitto.h>
#include <unistd.h>

#include "gwtab.h"
#include "mqtt_queue.h"
#include "rawrep.h"

static double prv_cpu(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + ts.tv_nsec / 1e9;
}

typedef struct msgbuf {
    char (*msg)[TRKD_MQTT_PAYLOAD_MAX];
    size_t *len;
    size_t n, cap;
} msgbuf_t;

static char *prv_slot(msgbuf_t *b)
{
    if (b->n == b->cap) {
        b->cap = b->cap ? 2 * b->cap : 1024;
        b->msg = realloc(b->msg, b->cap * sizeof *b->msg);
        b->len = realloc(b->len, b->cap * sizeof *b->len);
        if (!b->msg || !b->len) {
            fprintf(stderr, "bench_rawrep: out of memory\n");
            exit(1);
        }
    }
    return b->msg[b->n];
}

int main(int argc, char **argv)
{
    unsigned people = 10000, aps = 20, gateways = 4, seconds = 10, shards = 1, keep = 0, port = 0;
    struct mosquitto *mq = NULL;
    struct timespec start;
    const int64_t t0 = INT64_C(1797500000000000);
    msgbuf_t mb = {0};
    trkd_gwtab_t *gt = malloc(sizeof *gt);
    trkd_xdedup_t *dd = malloc(sizeof *dd);
    double enc_cpu = 0, dec_cpu = 0, c;
    uint64_t reports = 0, decoded = 0, kept = 0, copies = 0, bytes = 0, messages = 0;

    for (int i = 1; i + 1 < argc; i += 2) {
        unsigned v = (unsigned)strtoul(argv[i + 1], NULL, 10);
        if (strcmp(argv[i], "--people") == 0)
            people = v;
        else if (strcmp(argv[i], "--aps") == 0)
            aps = v;
        else if (strcmp(argv[i], "--gateways") == 0)
            gateways = v;
        else if (strcmp(argv[i], "--seconds") == 0)
            seconds = v;
        else if (strcmp(argv[i], "--shards") == 0)
            shards = v;
        else if (strcmp(argv[i], "--publish") == 0)
            port = v;
        else {
            fprintf(stderr,
                    "usage: bench_rawrep [--people N] [--aps A] [--gateways G] [--seconds S] [--shards K] "
                    "[--publish PORT]\n");
            return 2;
        }
    }
    if (!gt || !dd || !people || !aps || !gateways || !seconds || !shards) {
        fprintf(stderr, "bench_rawrep: bad arguments or out of memory\n");
        return 2;
    }
    if (port) {
        mosquitto_lib_init();
        mq = mosquitto_new("bench_rawrep", true, NULL);
        if (!mq || mosquitto_connect(mq, "127.0.0.1", (int)port, 30) != MOSQ_ERR_SUCCESS ||
            mosquitto_loop_start(mq) != MOSQ_ERR_SUCCESS) {
            fprintf(stderr, "bench_rawrep: cannot connect to 127.0.0.1:%u\n", port);
            return 1;
        }
    }
    clock_gettime(CLOCK_MONOTONIC, &start);
    trkd_gwtab_init(gt, 0, 5000000);
    trkd_xdedup_init(dd, 2000000);
    for (unsigned s = 0; s < seconds; s++) {
        /* Edges: each gateway batches the readings of its APs (AP a belongs to gateway a % G);
         * a second's packets are stamped in its first millisecond and published at once. */
        mb.n = 0;
        c = prv_cpu();
        for (unsigned g = 0; g < gateways; g++) {
            char gw[16];
            char *cur = NULL;
            size_t len = 0;
            int64_t tm = t0 + (int64_t)s * 1000000;
            snprintf(gw, sizeof gw, "gw%u", g);
            for (unsigned p = 0; p < people; p++) {
                for (unsigned a = g; a < aps; a += gateways) {
                    trkd_rawrep_t r = {.ap = 100 + a + (p % 50) * aps,
                                       .tag = 0x00124b0000000000ull + p,
                                       .tag_mode = 64,
                                       .has_seq = 1,
                                       .seq = (uint8_t)s,
                                       .rss_dbm = -40.0f - (float)((p + a) % 50),
                                       .t_kind = TRKD_RAWREP_T_DEVICE,
                                       .t_sniffer = (int64_t)s * 1000000 + p % 1000,
                                       .t_gw_us = tm + p % 1000};
                    if (cur && trkd_rawrep_append(cur, TRKD_MQTT_PAYLOAD_MAX, &len, tm, &r) == TRK_OK) {
                        reports++;
                        continue;
                    }
                    if (cur) {
                        mb.len[mb.n++] = len;
                        bytes += len;
                    }
                    cur = prv_slot(&mb);
                    if (trkd_rawrep_header(cur, TRKD_MQTT_PAYLOAD_MAX, gw, tm, tm + 1000, &len) != TRK_OK ||
                        trkd_rawrep_append(cur, TRKD_MQTT_PAYLOAD_MAX, &len, tm, &r) != TRK_OK)
                        return 1;
                    reports++;
                }
            }
            if (cur) {
                mb.len[mb.n++] = len;
                bytes += len;
            }
        }
        enc_cpu += prv_cpu() - c;
        messages += mb.n;
        for (size_t m = 0; mq && m < mb.n; m++) {
            char topic[96], gw[TRKD_RAWREP_GW_MAX + 1];
            sscanf(mb.msg[m], "R1 %63s", gw);
            snprintf(topic, sizeof topic, "trackd/raw/%s", gw);
            if (mosquitto_publish(mq, NULL, topic, (int)mb.len[m], mb.msg[m], 0, false) != MOSQ_ERR_SUCCESS)
                return 1;
        }
        if (mq) { /* real time: simulated second s ends at start + s + 1 */
            struct timespec due = start;
            due.tv_sec += (time_t)s + 1;
            clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &due, NULL);
        }
        /* Tracker: what mqttsrc.c does with each message before the aggregator. */
        c = prv_cpu();
        for (size_t m = 0; m < mb.n; m++) {
            trkd_rawrep_reader_t rd;
            trkd_rawrep_t r;
            trkd_gw_t *g;
            char err[128];
            int64_t now = t0 + (int64_t)s * 1000000 + 150000;
            if (trkd_rawrep_open(&rd, mb.msg[m], mb.len[m], err, sizeof err) != TRK_OK)
                return 1;
            g = trkd_gwtab_heard(gt, rd.gateway, now, NULL);
            trkd_gwtab_sent(gt, g, rd.sent_us, now);
            while (trkd_rawrep_next(&rd, &r, err, sizeof err) == TRK_OK) {
                decoded++;
                if (shards > 1 && trkd_rawrep_shard(r.tag, r.tag_mode, shards) != 0)
                    continue;
                if (trkd_xdedup_check(dd, &r, now)) {
                    copies++;
                    continue;
                }
                keep += (unsigned)(trkd_gwtab_map(gt, g, r.t_gw_us, now) <= now);
                kept++;
            }
        }
        dec_cpu += prv_cpu() - c;
    }
    printf("bench_rawrep: %u people x %u APs at 1 Hz over %u gateways, %u s, %u shard(s)\n", people, aps,
           gateways, seconds, shards);
    printf(
        "  reports %llu (%llu/s), messages %llu (%.0f/s, %.1f reports each), %.2f MB/s through the broker\n",
        (unsigned long long)reports, (unsigned long long)(reports / seconds), (unsigned long long)messages,
        (double)messages / seconds, (double)reports / (double)messages, (double)bytes / seconds / 1e6);
    printf("  edges, encode:   %.3f us per report, %.1f %% of one core in all\n",
           enc_cpu / (double)reports * 1e6, enc_cpu / seconds * 100.0);
    printf("  tracker, decode + filters: %.3f us per report, %.1f %% of one core; %llu kept, %llu copies\n",
           dec_cpu / (double)decoded * 1e6, dec_cpu / seconds * 100.0, (unsigned long long)kept,
           (unsigned long long)copies);
    if (mq) {
        sleep(1);
        mosquitto_disconnect(mq);
        mosquitto_loop_stop(mq, false);
        mosquitto_destroy(mq);
        mosquitto_lib_cleanup();
    }
    free(mb.msg);
    free(mb.len);
    free(gt);
    free(dd);
    return keep == kept ? 0 : 1;
}
