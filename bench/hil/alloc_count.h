// Counts every global operator new of the bench binary (alloc_count.cpp replaces them), so the
// bench can report the HIL pool's heap allocations after construction.
#pragma once

long heapAllocations();
