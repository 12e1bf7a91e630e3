// How a testbed process asks the kernel for timely wakeups: SCHED_FIFO at a fixed priority,
// so that a timer's wakeup preempts every ordinary (CFS) task, as compilers running beside the
// testbed, at once instead of waiting for its share of a core. Opt-in (`--rt-priority`): a
// real-time process that never sleeps would starve the machine, and the testbed's processes
// sleep between timers and datagrams.
#pragma once

namespace ncsmac::testbed {

// Every thread of the calling process to SCHED_FIFO at `priority` (1..99); 0 leaves the
// process as it is. std::invalid_argument outside 0..99, std::system_error when the kernel
// refuses (no CAP_SYS_NICE, or RLIMIT_RTPRIO below `priority`), naming the priority.
void set_real_time_priority(int priority);

}  // namespace ncsmac::testbed
