#pragma once
// A replaced global operator new that counts every allocation, for the tests
// that prove a loop allocates nothing. Link counting_allocator.cpp into the
// test executable.
namespace korevo::test {

long allocations();

}  // namespace korevo::test
