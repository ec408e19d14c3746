// Copyright 2026 The steer_tyre_kinematics authors
//
// Licensed under the Apache License, Version 2.0 (the "License");
// you may not use this file except in compliance with the License.
// You may obtain a copy of the License at
//
//     http://www.apache.org/licenses/LICENSE-2.0
//
// Unless required by applicable law or agreed to in writing, software
// distributed under the License is distributed on an "AS IS" BASIS,
// WITHOUT WARRANTIES OR CONDITIONS OF ANY KIND, either express or implied.
// See the License for the specific language governing permissions and
// limitations under the License.

// Benchmark receiver in C on rcl, the native counterpart of output_receiver.py: the same
// subscriptions (raw, reliable, KEEP_LAST DEPTH), the same 'ready' line SETTLE_S seconds after
// every topic has a publisher, and the same JSON record, at a fraction of the Python receiver's
// CPU time per message. output_receiver.py builds it and runs it with its topics and its
// QUEUE_DEPTH and SETTLE_S (output_receiver.py ... native); by hand:
//
//   native_receiver NAMESPACE OUTPUT_JSON DEPTH SETTLE_S [TOPIC TYPE STAMPED]...
//
// TYPE: 'std_msgs/msg/Float64'; STAMPED: 1 if the message starts with a std_msgs/Header.

#include <dlfcn.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "rcl/rcl.h"
#include "rcl/error_handling.h"
#include "rmw/serialized_message.h"

#define WAIT_TIMEOUT RCL_MS_TO_NS(200)
#define READY_POLL_NS 50000000L
#define INITIAL_CAPACITY 65536
// CDR: a 4-byte encapsulation header, then header.stamp as int32 sec, uint32 nanosec.
#define STAMP_OFFSET 4

typedef struct
{
  const char * topic;
  int stamped;
  rcl_subscription_t subscription;
  int64_t * stamps;  // the header stamps of a stamped topic, ns
  int64_t * arrivals;  // wall-clock arrival times, ns
  size_t count;
  size_t capacity;
} Output;

static volatile sig_atomic_t stop_requested = 0;

static void request_stop(int signal_number)
{
  (void)signal_number;
  stop_requested = 1;
}

static void fail(const char * what)
{
  fprintf(stderr, "native_receiver: %s: %s\n", what, rcl_get_error_string().str);
  exit(1);
}

static int64_t wall_clock_ns(void)
{
  struct timespec now;
  clock_gettime(CLOCK_REALTIME, &now);
  return (int64_t)now.tv_sec * 1000000000 + now.tv_nsec;
}

// The C type support of TYPE ('package/msg/Name'), from the package's typesupport_c library.
static const rosidl_message_type_support_t * type_support(const char * type)
{
  char package[128], name[128], library[300], symbol[400];
  if (sscanf(type, "%127[^/]/msg/%127s", package, name) != 2) {
    return NULL;
  }
  snprintf(library, sizeof library, "lib%s__rosidl_typesupport_c.so", package);
  void * handle = dlopen(library, RTLD_NOW | RTLD_GLOBAL);
  if (handle == NULL) {
    return NULL;
  }
  snprintf(
    symbol, sizeof symbol,
    "rosidl_typesupport_c__get_message_type_support_handle__%s__msg__%s", package, name);
  const rosidl_message_type_support_t * (*get_handle)(void) =
    (const rosidl_message_type_support_t * (*)(void))dlsym(handle, symbol);
  return get_handle == NULL ? NULL : get_handle();
}

static void record(Output * output, int64_t arrival, const rcl_serialized_message_t * message)
{
  if (output->count == output->capacity) {
    output->capacity *= 2;
    output->arrivals = realloc(output->arrivals, output->capacity * sizeof(int64_t));
    output->stamps = realloc(output->stamps, output->capacity * sizeof(int64_t));
    if (output->arrivals == NULL || output->stamps == NULL) {
      fprintf(stderr, "native_receiver: out of memory\n");
      exit(1);
    }
  }
  output->arrivals[output->count] = arrival;
  if (output->stamped) {
    int32_t sec = 0;
    uint32_t nanosec = 0;
    if (message->buffer_length >= STAMP_OFFSET + 8) {
      memcpy(&sec, message->buffer + STAMP_OFFSET, sizeof sec);
      memcpy(&nanosec, message->buffer + STAMP_OFFSET + 4, sizeof nanosec);
    }
    output->stamps[output->count] = (int64_t)sec * 1000000000 + nanosec;
  }
  output->count++;
}

// The record as output_receiver.py writes it: arrivals as [stamp, arrival] pairs of the stamped
// topics, counts and ordered arrivals of the others.
static void write_record(const char * path, const Output * outputs, int count)
{
  FILE * stream = fopen(path, "w");
  if (stream == NULL) {
    perror("native_receiver: cannot write the record");
    exit(1);
  }
  const char * separator = "";
  fputs("{\"arrivals\": {", stream);
  for (int i = 0; i < count; ++i) {
    if (!outputs[i].stamped) {
      continue;
    }
    fprintf(stream, "%s\"%s\": [", separator, outputs[i].topic);
    for (size_t k = 0; k < outputs[i].count; ++k) {
      fprintf(
        stream, "%s[%lld, %lld]", k ? ", " : "", (long long)outputs[i].stamps[k],
        (long long)outputs[i].arrivals[k]);
    }
    fputs("]", stream);
    separator = ", ";
  }
  fputs("}, \"counts\": {", stream);
  separator = "";
  for (int i = 0; i < count; ++i) {
    if (!outputs[i].stamped) {
      fprintf(stream, "%s\"%s\": %zu", separator, outputs[i].topic, outputs[i].count);
      separator = ", ";
    }
  }
  fputs("}, \"ordered_arrivals\": {", stream);
  separator = "";
  for (int i = 0; i < count; ++i) {
    if (outputs[i].stamped) {
      continue;
    }
    fprintf(stream, "%s\"%s\": [", separator, outputs[i].topic);
    for (size_t k = 0; k < outputs[i].count; ++k) {
      fprintf(stream, "%s%lld", k ? ", " : "", (long long)outputs[i].arrivals[k]);
    }
    fputs("]", stream);
    separator = ", ";
  }
  fputs("}}\n", stream);
  if (fclose(stream) != 0) {
    perror("native_receiver: cannot write the record");
    exit(1);
  }
}

static int every_topic_has_a_publisher(Output * outputs, int count)
{
  for (int i = 0; i < count; ++i) {
    size_t publishers = 0;
    if (rcl_subscription_get_publisher_count(
        &outputs[i].subscription, &publishers) != RCL_RET_OK)
    {
      fail("publisher count");
    }
    if (publishers == 0) {
      return 0;
    }
  }
  return 1;
}

int main(int argc, char ** argv)
{
  if (argc < 5 || (argc - 5) % 3 != 0) {
    fprintf(
      stderr,
      "usage: native_receiver NAMESPACE OUTPUT_JSON DEPTH SETTLE_S [TOPIC TYPE STAMPED]...\n");
    return 2;
  }
  const char * namespace_ = argv[1];
  const char * output_path = argv[2];
  const size_t depth = strtoul(argv[3], NULL, 10);
  // The time the publishers get to match this receiver after it has matched them all.
  const double settle_s = strtod(argv[4], NULL);
  char ** topics = argv + 5;
  const int count = (argc - 5) / 3;
  signal(SIGINT, request_stop);
  signal(SIGTERM, request_stop);

  rcl_allocator_t allocator = rcl_get_default_allocator();
  rcl_init_options_t init_options = rcl_get_zero_initialized_init_options();
  if (rcl_init_options_init(&init_options, allocator) != RCL_RET_OK) {
    fail("init options");
  }
  rcl_context_t context = rcl_get_zero_initialized_context();
  if (rcl_init(0, NULL, &init_options, &context) != RCL_RET_OK) {
    fail("init");
  }
  rcl_node_t node = rcl_get_zero_initialized_node();
  rcl_node_options_t node_options = rcl_node_get_default_options();
  if (rcl_node_init(&node, "output_receiver", namespace_, &context, &node_options) != RCL_RET_OK) {
    fail("node");
  }

  Output * outputs = calloc(count > 0 ? count : 1, sizeof(Output));
  for (int i = 0; i < count; ++i) {
    Output * output = &outputs[i];
    output->topic = topics[3 * i];
    output->stamped = atoi(topics[3 * i + 2]) != 0;
    output->capacity = INITIAL_CAPACITY;
    output->arrivals = malloc(output->capacity * sizeof(int64_t));
    output->stamps = malloc(output->capacity * sizeof(int64_t));
    if (output->arrivals == NULL || output->stamps == NULL) {
      fprintf(stderr, "native_receiver: out of memory\n");
      return 1;
    }
    const rosidl_message_type_support_t * support = type_support(topics[3 * i + 1]);
    if (support == NULL) {
      fprintf(stderr, "native_receiver: no C type support for %s\n", topics[3 * i + 1]);
      return 1;
    }
    rcl_subscription_options_t options = rcl_subscription_get_default_options();
    options.qos.history = RMW_QOS_POLICY_HISTORY_KEEP_LAST;
    options.qos.depth = depth;
    options.qos.reliability = RMW_QOS_POLICY_RELIABILITY_RELIABLE;
    output->subscription = rcl_get_zero_initialized_subscription();
    if (rcl_subscription_init(
        &output->subscription, &node, support, output->topic, &options) != RCL_RET_OK)
    {
      fail(output->topic);
    }
  }
  rcl_wait_set_t wait_set = rcl_get_zero_initialized_wait_set();
  if (rcl_wait_set_init(&wait_set, count, 0, 0, 0, 0, 0, &context, allocator) != RCL_RET_OK) {
    fail("wait set");
  }
  rcl_serialized_message_t message = rmw_get_zero_initialized_serialized_message();
  if (rmw_serialized_message_init(&message, 1024, &allocator) != RMW_RET_OK) {
    fail("message buffer");
  }

  const struct timespec ready_poll = {0, READY_POLL_NS};
  while (!stop_requested && !every_topic_has_a_publisher(outputs, count)) {
    nanosleep(&ready_poll, NULL);
  }
  // The arrays' pages faulted in now, not under the first inputs.
  for (int i = 0; i < count; ++i) {
    memset(outputs[i].arrivals, 0, outputs[i].capacity * sizeof(int64_t));
    memset(outputs[i].stamps, 0, outputs[i].capacity * sizeof(int64_t));
  }
  const time_t settle_whole_s = (time_t)settle_s;
  const struct timespec settle = {settle_whole_s, (long)((settle_s - settle_whole_s) * 1e9)};
  nanosleep(&settle, NULL);
  if (!stop_requested) {
    printf("ready\n");
    fflush(stdout);
  }

  while (!stop_requested) {
    if (rcl_wait_set_clear(&wait_set) != RCL_RET_OK) {
      fail("wait set clear");
    }
    for (int i = 0; i < count; ++i) {
      if (rcl_wait_set_add_subscription(&wait_set, &outputs[i].subscription, NULL) != RCL_RET_OK) {
        fail("wait set add");
      }
    }
    rcl_ret_t waited = rcl_wait(&wait_set, WAIT_TIMEOUT);
    if (waited == RCL_RET_TIMEOUT) {
      continue;
    }
    if (waited != RCL_RET_OK) {
      fail("wait");
    }
    for (int i = 0; i < count; ++i) {
      if (wait_set.subscriptions[i] == NULL) {
        continue;
      }
      while (rcl_take_serialized_message(&outputs[i].subscription, &message, NULL, NULL) ==
        RCL_RET_OK)
      {
        record(&outputs[i], wall_clock_ns(), &message);
      }
      rcl_reset_error();
    }
  }

  write_record(output_path, outputs, count);
  int finished = rmw_serialized_message_fini(&message) == RMW_RET_OK;
  for (int i = 0; i < count; ++i) {
    finished &= rcl_subscription_fini(&outputs[i].subscription, &node) == RCL_RET_OK;
  }
  finished &= rcl_wait_set_fini(&wait_set) == RCL_RET_OK;
  finished &= rcl_node_fini(&node) == RCL_RET_OK;
  finished &= rcl_shutdown(&context) == RCL_RET_OK;
  if (!finished) {
    fail("shut down");
  }
  return 0;
}
