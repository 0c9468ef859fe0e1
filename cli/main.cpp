#include <cstdio>
int main() { std::puts("isokit: under construction"); return 0; }
