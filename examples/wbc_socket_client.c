/* Minimal external controller in C: the force WBC (Eqs. 9-15) over the wbc-mujoco socket.
 *
 *   gcc -std=c99 -O2 -ffp-contract=off -o wbc_socket_client examples/wbc_socket_client.c -lm
 *   wbc-mujoco run scenarios/fig09_xy_translation.toml --controller tcp://127.0.0.1:5555 &
 *   ./wbc_socket_client 127.0.0.1 5555
 *
 * Protocol version 1 (docs/controller_protocol.md): 12-byte little-endian headers
 * {"WBCS", uint16 version, uint16 type, uint32 length}, then the payload. The gains are read
 * from the hello's JSON (the scenario's own controller) with a few lines of strstr/strtod:
 * this is a sketch for flight software, not a JSON parser. It supports the default variant
 * (M0 about the system mass centre, no thrust-moment term) and refuses the others.
 * -ffp-contract=off keeps a*b+c from being fused, so the arithmetic is that of the Python
 * controller, operation for operation. Assumes a little-endian host (x86-64, ARM).
 *
 * Exit status: 0 the run ended (END), 1 an error (printed on stderr).
 */
#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>

enum { HELLO = 1, CLIENT_HELLO = 2, OBSERVATION = 3, COMMAND = 4, END = 5, ERROR = 6 };
enum { MAX_AXES = 8, MAX_PAYLOAD = 1 << 20 };

static int read_all(int fd, void *buf, size_t n) {
    size_t got = 0;
    while (got < n) {
        ssize_t r = read(fd, (char *)buf + got, n - got);
        if (r <= 0) return -1;
        got += (size_t)r;
    }
    return 0;
}

static int write_all(int fd, const void *buf, size_t n) {
    size_t sent = 0;
    while (sent < n) {
        ssize_t w = write(fd, (const char *)buf + sent, n - sent);
        if (w <= 0) return -1;
        sent += (size_t)w;
    }
    return 0;
}

/* Reads one frame into buf (malloc'd, NUL-terminated); returns its type, or -1. */
static int read_frame(int fd, char **buf, uint32_t *length) {
    unsigned char head[12];
    uint16_t version, type;
    if (read_all(fd, head, sizeof head) != 0 || memcmp(head, "WBCS", 4) != 0) return -1;
    memcpy(&version, head + 4, 2);
    memcpy(&type, head + 6, 2);
    memcpy(length, head + 8, 4);
    if (version != 1 || *length > MAX_PAYLOAD) return -1;
    *buf = realloc(*buf, *length + 1);
    if (*buf == NULL || read_all(fd, *buf, *length) != 0) return -1;
    (*buf)[*length] = '\0';
    return type;
}

static int send_frame(int fd, uint16_t type, const void *payload, uint32_t length) {
    unsigned char head[12];
    uint16_t version = 1;
    memcpy(head, "WBCS", 4);
    memcpy(head + 4, &version, 2);
    memcpy(head + 6, &type, 2);
    memcpy(head + 8, &length, 4);
    return write_all(fd, head, sizeof head) || write_all(fd, payload, length);
}

/* The numbers of "key": [a, b, ...] in the JSON text; returns how many were read. */
static int json_numbers(const char *json, const char *key, double *out, int max) {
    char pattern[64];
    snprintf(pattern, sizeof pattern, "\"%s\": [", key);
    const char *p = strstr(json, pattern);
    int n = 0;
    if (p == NULL) return 0;
    p += strlen(pattern);
    while (n < max && *p != ']') {
        char *end;
        out[n++] = strtod(p, &end);
        p = end;
        while (*p == ',' || *p == ' ') p++;
    }
    return n;
}

int main(int argc, char **argv) {
    if (argc != 3) {
        fprintf(stderr, "usage: %s HOST PORT\n", argv[0]);
        return 1;
    }
    int fd = socket(AF_INET, SOCK_STREAM, 0), one = 1;
    struct sockaddr_in addr = {.sin_family = AF_INET, .sin_port = htons((uint16_t)atoi(argv[2]))};
    if (inet_pton(AF_INET, argv[1], &addr.sin_addr) != 1 || connect(fd, (struct sockaddr *)&addr, sizeof addr) != 0) {
        perror("connect");
        return 1;
    }
    setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);

    char *buf = NULL;
    uint32_t length, n_obs, n_cmd;
    if (read_frame(fd, &buf, &length) != HELLO || length < 24) {
        fprintf(stderr, "error: no HELLO from the testbed\n");
        return 1;
    }
    memcpy(&n_obs, buf, 4); /* uint32 observation size, uint32 command size, float64 period, uint64 periods */
    memcpy(&n_cmd, buf + 4, 4);
    const char *json = buf + 24;
    double k0[MAX_AXES], zc[MAX_AXES], z0[MAX_AXES];
    int n = (int)n_cmd;
    if (n > MAX_AXES || strstr(json, "\"type\": \"force_wbc\"") == NULL || json_numbers(json, "k0", k0, n) != n ||
        json_numbers(json, "zc", zc, n) != n || json_numbers(json, "z0", z0, n) != n ||
        strstr(json, "\"moment_axis\": \"system_com\"") == NULL ||
        strstr(json, "\"thrust_moment_in_torque_integral\": false") == NULL) {
        fprintf(stderr, "error: this client runs the default force WBC only\n");
        return 1;
    }
    int use_interface = strstr(json, "\"use_interface\": true") != NULL;
    double inv_zc[MAX_AXES], inv_z0[MAX_AXES], int_fc[MAX_AXES] = {0}, int_f0[MAX_AXES] = {0}, f0_prev[MAX_AXES];
    for (int i = 0; i < n; i++) {
        inv_zc[i] = 1.0 / zc[i];
        inv_z0[i] = use_interface ? 1.0 / z0[i] : 0.0;
    }
    send_frame(fd, CLIENT_HELLO, "", 0);

    /* Observation layout: position at 0, applied at n, interface at 2n, reference in the last n. */
    double t_prev = 0.0, y[64], t;
    unsigned char reply[8 + 8 * MAX_AXES];
    int first = 1;
    for (;;) {
        int type = read_frame(fd, &buf, &length);
        if (type == OBSERVATION && length == 16 + 8 * n_obs && n_obs <= 64) {
            uint64_t k;
            memcpy(&k, buf, 8);
            memcpy(&t, buf + 8, 8);
            memcpy(y, buf + 16, 8 * n_obs);
            const double *q0 = y, *applied = y + n, *f0 = y + 2 * n, *r = y + n_obs - n;
            if (!first) {
                double dt = t - t_prev;
                for (int i = 0; i < n; i++) {
                    int_fc[i] += applied[i] * dt;
                    int_f0[i] += 0.5 * dt * (f0[i] + f0_prev[i]);
                }
            }
            first = 0;
            t_prev = t;
            memcpy(reply, &k, 8);
            for (int i = 0; i < n; i++) {
                f0_prev[i] = f0[i];
                double b = 0.5 * (q0[i] - int_fc[i] * inv_zc[i] + int_f0[i] * inv_z0[i]);
                double c = 0.5 * r[i] + b;
                double u = k0[i] * (c - q0[i]);
                memcpy(reply + 8 + 8 * i, &u, 8);
            }
            send_frame(fd, COMMAND, reply, 8 + 8 * n_cmd);
        } else if (type == END) {
            printf("end: %s\n", buf);
            return 0;
        } else {
            fprintf(stderr, "error: %s\n", type == ERROR ? buf : "unexpected frame");
            return 1;
        }
    }
}
