plantshadow_library(core DEPS Threads::Threads)
