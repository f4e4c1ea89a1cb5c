// Counts every global operator new of the binary that links alloc_count.cpp (it replaces the global
// operators), so a test or bench can prove a part runs in fixed memory after construction. Link it
// into a binary once: core_tests and the HIL bench do.
#pragma once

long heapAllocations();
