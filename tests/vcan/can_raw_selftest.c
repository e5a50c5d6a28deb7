/* can_raw_selftest: proves that a host-built binary, run through vm-run.sh, talks to the
 * guest kernel's CAN stack. Two CAN_RAW sockets bound to one interface (default vcan0):
 * the receiver has a CAN_RAW_FILTER for ID 0x123 only; the sender sends 0x124 (must be
 * filtered out) and then 0x123#DEADBEEF, which the receiver must get, with a kernel
 * receive timestamp. Exit 0 on success, 1 on failure, 77 when AF_CAN is missing (e.g.
 * when run directly on a host whose kernel has no CAN support). */
#include <errno.h>
#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <stdio.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

static int open_bound(const char *ifname) {
    int s = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK, CAN_RAW);
    if (s < 0) return -1;
    struct ifreq ifr;
    memset(&ifr, 0, sizeof ifr);
    snprintf(ifr.ifr_name, sizeof ifr.ifr_name, "%s", ifname);
    if (ioctl(s, SIOCGIFINDEX, &ifr) < 0) { perror("SIOCGIFINDEX"); close(s); return -2; }
    struct sockaddr_can addr;
    memset(&addr, 0, sizeof addr);
    addr.can_family = AF_CAN;
    addr.can_ifindex = ifr.ifr_ifindex;
    if (bind(s, (struct sockaddr *)&addr, sizeof addr) < 0) { perror("bind"); close(s); return -2; }
    return s;
}

static int send_frame(int s, canid_t id, const unsigned char *data, unsigned char len) {
    struct can_frame f;
    memset(&f, 0, sizeof f);
    f.can_id = id;
    f.len = len;
    memcpy(f.data, data, len);
    ssize_t n = write(s, &f, sizeof f);
    if (n != (ssize_t)sizeof f) { perror("write"); return -1; }
    return 0;
}

int main(int argc, char **argv) {
    const char *ifname = argc > 1 ? argv[1] : "vcan0";
    int tx = open_bound(ifname);
    if (tx == -1) {
        fprintf(stderr, "socket(PF_CAN, SOCK_RAW, CAN_RAW): %s\n", strerror(errno));
        return (errno == EAFNOSUPPORT || errno == EPROTONOSUPPORT) ? 77 : 1;
    }
    if (tx < 0) return 1;
    int rx = open_bound(ifname);
    if (rx < 0) return 1;
    struct can_filter flt = {.can_id = 0x123, .can_mask = CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG};
    if (setsockopt(rx, SOL_CAN_RAW, CAN_RAW_FILTER, &flt, sizeof flt) < 0) { perror("CAN_RAW_FILTER"); return 1; }
    int on = 1;
    if (setsockopt(rx, SOL_SOCKET, SO_TIMESTAMP, &on, sizeof on) < 0) { perror("SO_TIMESTAMP"); return 1; }

    const unsigned char other[2] = {0x01, 0x02}, payload[4] = {0xDE, 0xAD, 0xBE, 0xEF};
    if (send_frame(tx, 0x124, other, sizeof other) || send_frame(tx, 0x123, payload, sizeof payload)) return 1;

    struct pollfd p = {.fd = rx, .events = POLLIN};
    int r = poll(&p, 1, 5000);
    if (r <= 0) { fprintf(stderr, "no frame received on %s within 5 s\n", ifname); return 1; }
    struct can_frame f;
    char ctrl[CMSG_SPACE(sizeof(struct timeval))];
    struct iovec iov = {.iov_base = &f, .iov_len = sizeof f};
    struct msghdr msg = {.msg_iov = &iov, .msg_iovlen = 1, .msg_control = ctrl, .msg_controllen = sizeof ctrl};
    ssize_t n = recvmsg(rx, &msg, 0);
    if (n != (ssize_t)sizeof f) { perror("recvmsg"); return 1; }
    int have_ts = 0;
    for (struct cmsghdr *c = CMSG_FIRSTHDR(&msg); c; c = CMSG_NXTHDR(&msg, c))
        if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMP) have_ts = 1;
    if (f.can_id != 0x123 || f.len != 4 || memcmp(f.data, payload, 4) != 0) {
        fprintf(stderr, "unexpected frame id=%03X len=%u (the filter let 0x124 through?)\n",
                (unsigned)f.can_id, (unsigned)f.len);
        return 1;
    }
    if (!have_ts) { fprintf(stderr, "no SO_TIMESTAMP control message\n"); return 1; }
    /* The sender must not see its own frame (CAN_RAW_RECV_OWN_MSGS is off by default). */
    struct pollfd q = {.fd = tx, .events = POLLIN};
    if (poll(&q, 1, 100) > 0) { fprintf(stderr, "sender received its own frame\n"); return 1; }
    printf("can_raw_selftest: %s: sent 124#0102 and 123#DEADBEEF, filter passed only 123#DEADBEEF, "
           "with kernel timestamp\n", ifname);
    close(rx);
    close(tx);
    return 0;
}
