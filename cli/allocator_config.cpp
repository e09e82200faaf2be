// jemalloc's start-up options, read from this symbol when jemalloc is the
// process allocator (cli/CMakeLists.txt links it when found).
//
// thp:always asks for transparent huge pages on jemalloc's extents
// (madvise(MADV_HUGEPAGE); a no-op where the kernel disables THP). A perf
// profile of an exact 1,000-curve run spent 15 % of its time in page faults:
// the exact backend's GMP rationals and nets touch tens of megabytes of
// fresh memory, one 4 KiB fault each; with huge pages the minor faults went
// from 18,100 to 1,609 and ms.pipeline down by about a fifth (C 1,000 and
// D 954, both backends alike; docs/design.md, "The exact number type").
extern "C" {
const char* malloc_conf = "thp:always";
}
