aniclipart_add_module(core
  SOURCES atomic_file.cpp progress.cpp
  PUBLIC_DEPS Threads::Threads)
