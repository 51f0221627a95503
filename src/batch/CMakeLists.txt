# batch: job files, sharded resumable batch runs of `animate`, Slurm job arrays (docs/batch.md).
aniclipart_add_module(batch
  SOURCES job_file.cpp batch.cpp slurm.cpp
  PUBLIC_DEPS aniclipart::core aniclipart::animate nlohmann_json::nlohmann_json
  PCH_TORCH)
