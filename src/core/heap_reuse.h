#pragma once
// Keeps the heap's freed memory for the next allocation instead of handing it back to the
// kernel. Each image allocates some 60 MB of buffers (sample sums, features, denoiser planes)
// and frees them again; with glibc's defaults the large ones are mmap'd and unmapped each time,
// so every image paid for page faults and the kernel's zeroing of fresh pages again
// (bin_picking_30, 4 views at 3 spp: 102k minor page faults, 35k with this). Call once, at the
// start of main. No effect on results.
namespace binsynth {

void keepFreedHeapForReuse();

}  // namespace binsynth
