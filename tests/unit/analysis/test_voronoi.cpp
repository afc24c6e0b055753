#include <gtest/gtest.h>

// placeholder: tests arrive with the implementation
