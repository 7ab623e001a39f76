/* lfe_count: exact count of executed guest instructions between two marker functions.
 *
 * A TCG plugin for QEMU 7.2 (plugin API version 1), built by toolchain/qemu-plugin-build.sh
 * against the qemu-plugin.h of Debian's own qemu source package. Used by make target-perf
 * (tests/targets/perf.py, docs/design/performance.md).
 *
 * Arguments (-plugin lfe_count.so,begin=ADDR,end=ADDR,out=FILE):
 *   begin=ADDR  guest address of the first instruction of the begin marker (hex 0x... or decimal;
 *               bit 0, the Thumb bit of an ARM symbol, is ignored)
 *   end=ADDR    the same for the end marker
 *   out=FILE    where to write the counts (default: the plugin output, stderr)
 *
 * Counting: every translated instruction gets an inline 64-bit add of 1 to one counter, so the
 * counter is exact at instruction granularity whatever the translation-block boundaries are (a TB
 * left early by an exception counts only the instructions that began). The first instruction of
 * each marker gets an exec callback that reads the counter. For each begin..end pair the raw
 * count c_end - c_begin is written: it includes the begin marker's own instructions, the call of
 * the end marker and the order of the inline add against the callback on the marker's first
 * instruction, all of them constant, so the user subtracts the raw count of an empty interval
 * (begin immediately followed by end) measured in the same run. Single vCPU only (the M7 board,
 * and a single-threaded linux-user program): the counter is not per vCPU.
 *
 * Output: one line per interval "<index> <raw count>", then "# intervals=<n> mean=<m> max=<max>
 * max_index=<i> min=<min> total=<instructions executed> unmatched_begin=<n> unmatched_end=<n>".
 */
#include <glib.h>
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <qemu-plugin.h>

QEMU_PLUGIN_EXPORT int qemu_plugin_version = QEMU_PLUGIN_VERSION;

static uint64_t g_insns;          /* executed instructions (inline adds) */
static uint64_t g_begin_addr, g_end_addr;
static int g_in_interval;
static uint64_t g_start;          /* counter at the begin marker */
static GArray* g_counts;          /* uint64_t per closed interval */
static uint64_t g_unmatched_begin, g_unmatched_end;
static char* g_out_path;

static void on_begin(unsigned int vcpu, void* udata) {
  (void)vcpu;
  (void)udata;
  if (g_in_interval) g_unmatched_begin++; /* a begin without end: restart the interval */
  g_in_interval = 1;
  g_start = g_insns;
}

static void on_end(unsigned int vcpu, void* udata) {
  (void)vcpu;
  (void)udata;
  if (!g_in_interval) {
    g_unmatched_end++;
    return;
  }
  uint64_t n = g_insns - g_start;
  g_array_append_val(g_counts, n);
  g_in_interval = 0;
}

static void on_tb_trans(qemu_plugin_id_t id, struct qemu_plugin_tb* tb) {
  (void)id;
  size_t n = qemu_plugin_tb_n_insns(tb);
  for (size_t i = 0; i < n; i++) {
    struct qemu_plugin_insn* insn = qemu_plugin_tb_get_insn(tb, i);
    qemu_plugin_register_vcpu_insn_exec_inline(insn, QEMU_PLUGIN_INLINE_ADD_U64, &g_insns, 1);
    uint64_t pc = qemu_plugin_insn_vaddr(insn);
    if (pc == g_begin_addr) {
      qemu_plugin_register_vcpu_insn_exec_cb(insn, on_begin, QEMU_PLUGIN_CB_NO_REGS, NULL);
    } else if (pc == g_end_addr) {
      qemu_plugin_register_vcpu_insn_exec_cb(insn, on_end, QEMU_PLUGIN_CB_NO_REGS, NULL);
    }
  }
}

static void on_plugin_exit(qemu_plugin_id_t id, void* p) {
  (void)id;
  (void)p;
  GString* s = g_string_new(NULL);
  uint64_t max = 0, min = 0, sum = 0;
  guint max_i = 0;
  for (guint i = 0; i < g_counts->len; i++) {
    uint64_t c = g_array_index(g_counts, uint64_t, i);
    g_string_append_printf(s, "%u %" PRIu64 "\n", i, c);
    sum += c;
    if (i == 0 || c > max) {
      max = c;
      max_i = i;
    }
    if (i == 0 || c < min) min = c;
  }
  g_string_append_printf(s,
                         "# intervals=%u mean=%.3f max=%" PRIu64 " max_index=%u min=%" PRIu64
                         " total=%" PRIu64 " unmatched_begin=%" PRIu64 " unmatched_end=%" PRIu64 "\n",
                         g_counts->len, g_counts->len ? (double)sum / g_counts->len : 0.0, max, max_i,
                         min, g_insns, g_unmatched_begin, g_unmatched_end + (uint64_t)g_in_interval);
  if (g_out_path) {
    FILE* f = fopen(g_out_path, "w");
    if (f) {
      fputs(s->str, f);
      fclose(f);
    } else {
      qemu_plugin_outs("lfe_count: cannot open the output file\n");
    }
  } else {
    qemu_plugin_outs(s->str);
  }
  g_string_free(s, TRUE);
}

static int parse_addr(const char* text, uint64_t* out) {
  char* end = NULL;
  unsigned long long v = strtoull(text, &end, 0);
  if (end == text || *end != '\0') return -1;
  *out = (uint64_t)v & ~(uint64_t)1; /* Thumb bit */
  return 0;
}

QEMU_PLUGIN_EXPORT int qemu_plugin_install(qemu_plugin_id_t id, const qemu_info_t* info, int argc,
                                           char** argv) {
  (void)info;
  int have_begin = 0, have_end = 0;
  for (int i = 0; i < argc; i++) {
    const char* a = argv[i];
    if (strncmp(a, "begin=", 6) == 0 && parse_addr(a + 6, &g_begin_addr) == 0) {
      have_begin = 1;
    } else if (strncmp(a, "end=", 4) == 0 && parse_addr(a + 4, &g_end_addr) == 0) {
      have_end = 1;
    } else if (strncmp(a, "out=", 4) == 0 && a[4] != '\0') {
      g_out_path = g_strdup(a + 4);
    } else {
      fprintf(stderr, "lfe_count: bad argument '%s' (begin=ADDR,end=ADDR[,out=FILE])\n", a);
      return -1;
    }
  }
  if (!have_begin || !have_end || g_begin_addr == g_end_addr) {
    fprintf(stderr, "lfe_count: needs begin=ADDR and end=ADDR (distinct)\n");
    return -1;
  }
  g_counts = g_array_new(FALSE, FALSE, sizeof(uint64_t));
  qemu_plugin_register_vcpu_tb_trans_cb(id, on_tb_trans);
  qemu_plugin_register_atexit_cb(id, on_plugin_exit, NULL);
  return 0;
}
