/* A Cyclone DDS peer of teleop-dds's ROS 2 mode, a stand-in for a ROS 2 node on Cyclone DDS
 * (rmw_cyclonedds): DDS topics rt/teleop/... of the types that msg_to_idl.py derives from
 * the .msg files of ros2/teleop_msgs, compiled by Cyclone's idlc. No teleop-dds code.
 *
 * By default a reader of every topic with the default ROS 2 QoS (reliable, volatile, keep
 * last 10): prints one line per sample received, the DDS topic, then every field as
 * name=value (doubles with 17 significant digits, sequences comma-separated, strings in
 * quotes). Prints "ready" once its readers exist; runs until SIGINT/SIGTERM or --duration.
 *
 * --publish-glove N: instead a writer of N samples on rt/teleop/glove at 100 Hz, the last
 * one with a model no constant names; each printed as "sent" and its fields as above. It
 * offers the QoS the project's readers request (a 50 ms deadline, a 1 s liveliness lease);
 * with --ros-default-qos it offers ROS 2's default publisher QoS instead (neither). Exit 3
 * when no reader matched within 5 s.
 *
 *   teleop-test-cyclone-peer [--domain N] [--duration S]
 *   teleop-test-cyclone-peer [--domain N] --publish-glove N [--ros-default-qos]
 */
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "dds/dds.h"
#include "teleop_msgs_ros.h"

static volatile sig_atomic_t stop_requested = 0;
static void on_signal(int sig) { (void)sig; stop_requested = 1; }

static void print_seq(const char *name, const dds_sequence_double *s) {
  printf(" %s=", name);
  for (uint32_t i = 0; i < s->_length; ++i) printf(i ? ",%.17g" : "%.17g", s->_buffer[i]);
}

static void print_header(const struct std_msgs_msg_dds__Header_ *h, uint64_t seq,
                         int64_t origin, const char *source) {
  printf(" header.stamp.sec=%d header.stamp.nanosec=%u header.frame_id=\"%s\" seq=%llu"
         " origin_stamp_ns=%lld source=\"%s\"",
         (int)h->stamp.sec, (unsigned)h->stamp.nanosec, h->frame_id ? h->frame_id : "",
         (unsigned long long)seq, (long long)origin, source);
}

static void print_pose(const char *name, const struct geometry_msgs_msg_dds__Pose_ *p) {
  printf(" %s.position=%.17g,%.17g,%.17g %s.orientation.xyzw=%.17g,%.17g,%.17g,%.17g", name,
         p->position.x, p->position.y, p->position.z, name, p->orientation.x,
         p->orientation.y, p->orientation.z, p->orientation.w);
}

static void print_glove(const void *v) {
  const teleop_msgs_msg_dds__GloveSample_ *s = v;
  print_header(&s->header, s->seq, s->origin_stamp_ns, s->source);
  printf(" model=%u", (unsigned)s->model);
  print_seq("values", &s->values);
  printf(" performed=%d", (int)s->performed);
}

static void print_wrist(const void *v) {
  const teleop_msgs_msg_dds__WristPose_ *s = v;
  print_header(&s->header, s->seq, s->origin_stamp_ns, s->source);
  print_pose("pose", &s->pose);
  printf(" deadman=%d", s->deadman ? 1 : 0);
}

static void print_hand_command(const void *v) {
  const teleop_msgs_msg_dds__HandCommand_ *s = v;
  print_header(&s->header, s->seq, s->origin_stamp_ns, s->source);
  printf(" mode=%u grasp_type=%d progress=%.17g alpha=", (unsigned)s->mode, (int)s->grasp_type,
         s->progress);
  for (int i = 0; i < 9; ++i) printf(i ? ",%.17g" : "%.17g", s->alpha[i]);
  print_seq("joints", &s->joints);
}

static void print_arm_command(const void *v) {
  const teleop_msgs_msg_dds__ArmCommand_ *s = v;
  print_header(&s->header, s->seq, s->origin_stamp_ns, s->source);
  print_pose("target", &s->target);
  printf(" engaged=%d", s->engaged ? 1 : 0);
}

static void print_hand_state(const void *v) {
  const teleop_msgs_msg_dds__HandState_ *s = v;
  print_header(&s->header, s->seq, s->origin_stamp_ns, s->source);
  printf(" status=%u applied_command_seq=%llu", (unsigned)s->status,
         (unsigned long long)s->applied_command_seq);
  print_seq("joints", &s->joints);
  printf(" command_source=\"%s\" command_writers=%u", s->command_source,
         (unsigned)s->command_writers);
}

static void print_arm_state(const void *v) {
  const teleop_msgs_msg_dds__ArmState_ *s = v;
  print_header(&s->header, s->seq, s->origin_stamp_ns, s->source);
  printf(" status=%u applied_command_seq=%llu", (unsigned)s->status,
         (unsigned long long)s->applied_command_seq);
  print_seq("joints", &s->joints);
  print_pose("ee_pose", &s->ee_pose);
  print_pose("target", &s->target);
  print_seq("joint_velocities", &s->joint_velocities);
  printf(" manipulability=%.17g refused_commands=%llu joint_limit_events=%llu"
         " velocity_limit_events=%llu singularity_events=%llu command_source=\"%s\""
         " command_writers=%u",
         s->manipulability, (unsigned long long)s->refused_commands,
         (unsigned long long)s->joint_limit_events, (unsigned long long)s->velocity_limit_events,
         (unsigned long long)s->singularity_events, s->command_source,
         (unsigned)s->command_writers);
}

static void print_collect_prompt(const void *v) {
  const teleop_msgs_msg_dds__CollectPrompt_ *s = v;
  print_header(&s->header, s->seq, s->origin_stamp_ns, s->source);
  printf(" step=%u steps=%u kind=%u gesture=%d level=%.17g repetition=%d phase=%u"
         " phase_s=%.17g phase_elapsed_s=%.17g",
         (unsigned)s->step, (unsigned)s->steps, (unsigned)s->kind, (int)s->gesture, s->level,
         (int)s->repetition, (unsigned)s->phase, s->phase_s, s->phase_elapsed_s);
  print_seq("motors", &s->motors);
}

struct topic {
  const char *name;
  const dds_topic_descriptor_t *desc;
  void (*print)(const void *);
  dds_entity_t reader;
};

static struct topic topics[] = {
    {"rt/teleop/glove", &teleop_msgs_msg_dds__GloveSample__desc, print_glove, 0},
    {"rt/teleop/wrist", &teleop_msgs_msg_dds__WristPose__desc, print_wrist, 0},
    {"rt/teleop/hand/command", &teleop_msgs_msg_dds__HandCommand__desc, print_hand_command, 0},
    {"rt/teleop/arm/command", &teleop_msgs_msg_dds__ArmCommand__desc, print_arm_command, 0},
    {"rt/teleop/hand/state", &teleop_msgs_msg_dds__HandState__desc, print_hand_state, 0},
    {"rt/teleop/arm/state", &teleop_msgs_msg_dds__ArmState__desc, print_arm_state, 0},
    {"rt/teleop/collect/prompt", &teleop_msgs_msg_dds__CollectPrompt__desc, print_collect_prompt,
     0},
};
#define NTOPICS (sizeof topics / sizeof topics[0])

static int usage(FILE *to, int code) {
  fprintf(to,
          "usage: teleop-test-cyclone-peer [--domain N] [--duration S]\n"
          "       teleop-test-cyclone-peer [--domain N] --publish-glove N [--ros-default-qos]\n"
          "Subscribes with Cyclone DDS to every rt/teleop/... topic of teleop-dds's ROS 2 mode\n"
          "(ROS 2 default QoS) and prints each sample received as one line on stdout; or\n"
          "publishes N glove samples (the last with an undefined model) and prints each.\n");
  return code;
}

static int publish_glove(dds_entity_t participant, long count, int ros_default_qos) {
  dds_qos_t *qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 10);
  if (!ros_default_qos) {
    dds_qset_deadline(qos, DDS_MSECS(50));
    dds_qset_liveliness(qos, DDS_LIVELINESS_AUTOMATIC, DDS_SECS(1));
  }
  const dds_entity_t topic = dds_create_topic(
      participant, &teleop_msgs_msg_dds__GloveSample__desc, "rt/teleop/glove", NULL, NULL);
  const dds_entity_t writer = topic < 0 ? topic : dds_create_writer(participant, topic, qos, NULL);
  dds_delete_qos(qos);
  if (writer < 0) {
    fprintf(stderr, "cannot create the writer of rt/teleop/glove: %s\n", dds_strretcode(-writer));
    return 1;
  }
  const dds_time_t give_up = dds_time() + DDS_SECS(5);
  dds_publication_matched_status_t st;
  for (;;) {
    if (dds_get_publication_matched_status(writer, &st) == 0 && st.current_count > 0) break;
    if (stop_requested || dds_time() > give_up) {
      printf("no reader matched\n");
      fflush(stdout);
      return 3;
    }
    dds_sleepfor(DDS_MSECS(10));
  }
  printf("matched\n");
  dds_sleepfor(DDS_MSECS(300));  /* the reader's side of the match */
  double values[3];
  for (long i = 0; i < count && !stop_requested; ++i) {
    teleop_msgs_msg_dds__GloveSample_ s;
    memset(&s, 0, sizeof s);
    s.header.stamp.sec = 1700000000 + (int32_t)i;
    s.header.stamp.nanosec = (uint32_t)(1000 * i + 7);
    s.header.frame_id = "glove_frame";
    s.seq = (uint64_t)i;
    s.origin_stamp_ns = -5 - i;
    snprintf(s.source, sizeof s.source, "cyclone@test");
    s.model = i == count - 1 ? 9 : (uint8_t)(i % 2);
    values[0] = 0.5 * (double)i;
    values[1] = -1.0 / (double)(i + 1);
    values[2] = 1e-9 * (double)i;
    s.values._buffer = values;
    s.values._length = s.values._maximum = 3;
    s.values._release = false;
    s.performed = (int32_t)i - 1;
    const dds_return_t rc = dds_write(writer, &s);
    if (rc != 0) {
      fprintf(stderr, "dds_write: %s\n", dds_strretcode(-rc));
      return 1;
    }
    printf("sent");
    print_glove(&s);
    printf("\n");
    fflush(stdout);
    dds_sleepfor(DDS_MSECS(10));
  }
  dds_wait_for_acks(writer, DDS_SECS(2));
  return 0;
}

static int parse_number(const char *text, long lo, long hi, long *out) {
  char *end = NULL;
  errno = 0;
  const long v = strtol(text, &end, 10);
  if (errno != 0 || end == text || *end != '\0' || v < lo || v > hi) return 0;
  *out = v;
  return 1;
}

int main(int argc, char **argv) {
  long domain = 0, duration = 0, publish = 0;
  int ros_default_qos = 0;
  for (int i = 1; i < argc; ++i) {
    if (strcmp(argv[i], "--help") == 0) return usage(stdout, 0);
    if (strcmp(argv[i], "--domain") == 0 && i + 1 < argc) {
      if (!parse_number(argv[++i], 0, 232, &domain)) {
        fprintf(stderr, "--domain: got %s, expected a DDS domain id in [0, 232]\n", argv[i]);
        return 2;
      }
    } else if (strcmp(argv[i], "--duration") == 0 && i + 1 < argc) {
      if (!parse_number(argv[++i], 1, 86400, &duration)) {
        fprintf(stderr, "--duration: got %s, expected seconds in [1, 86400]\n", argv[i]);
        return 2;
      }
    } else if (strcmp(argv[i], "--publish-glove") == 0 && i + 1 < argc) {
      if (!parse_number(argv[++i], 1, 100000, &publish)) {
        fprintf(stderr, "--publish-glove: got %s, expected a sample count in [1, 100000]\n", argv[i]);
        return 2;
      }
    } else if (strcmp(argv[i], "--ros-default-qos") == 0) {
      ros_default_qos = 1;
    } else {
      fprintf(stderr, "unknown argument %s\n", argv[i]);
      return usage(stderr, 2);
    }
  }
  if (ros_default_qos && publish == 0) {
    fprintf(stderr, "--ros-default-qos applies to --publish-glove only\n");
    return 2;
  }
  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);

  const dds_entity_t participant = dds_create_participant((dds_domainid_t)domain, NULL, NULL);
  if (participant < 0) {
    fprintf(stderr, "dds_create_participant: %s\n", dds_strretcode(-participant));
    return 1;
  }
  if (publish > 0) {
    const int rc = publish_glove(participant, publish, ros_default_qos);
    dds_delete(participant);
    return rc;
  }
  /* The default QoS of a ROS 2 subscription (rmw_qos_profile_default). */
  dds_qos_t *qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 10);
  for (size_t t = 0; t < NTOPICS; ++t) {
    const dds_entity_t topic = dds_create_topic(participant, topics[t].desc, topics[t].name, NULL, NULL);
    if (topic < 0) {
      fprintf(stderr, "dds_create_topic %s: %s\n", topics[t].name, dds_strretcode(-topic));
      return 1;
    }
    topics[t].reader = dds_create_reader(participant, topic, qos, NULL);
    if (topics[t].reader < 0) {
      fprintf(stderr, "dds_create_reader %s: %s\n", topics[t].name,
              dds_strretcode(-topics[t].reader));
      return 1;
    }
  }
  dds_delete_qos(qos);
  printf("ready\n");
  fflush(stdout);

  const dds_time_t end = duration > 0 ? dds_time() + DDS_SECS(duration) : 0;
  void *samples[1] = {NULL};
  dds_sample_info_t info[1];
  while (!stop_requested && (end == 0 || dds_time() < end)) {
    int got = 0;
    for (size_t t = 0; t < NTOPICS; ++t) {
      for (;;) {
        samples[0] = NULL;  /* Cyclone lends its own buffer */
        const dds_return_t n = dds_take(topics[t].reader, samples, info, 1, 1);
        if (n <= 0) break;
        if (info[0].valid_data) {
          printf("%s", topics[t].name);
          topics[t].print(samples[0]);
          printf("\n");
          ++got;
        }
        dds_return_loan(topics[t].reader, samples, n);
      }
    }
    fflush(stdout);
    if (got == 0) dds_sleepfor(DDS_MSECS(5));
  }
  dds_delete(participant);
  return 0;
}
