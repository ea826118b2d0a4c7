# The deployment files (compose, .dockerignore, Dockerfile, Kubernetes) checked as data: no Docker
# engine runs on the build machines.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME docker.deployment_files
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_docker_files.py ${VOXEL_SOURCE_DIR})
set_tests_properties(docker.deployment_files PROPERTIES LABELS docker)
# The partitioned ingest's Kubernetes Indexed Job and Slurm array script (docs/scale.md).
add_test(NAME docker.partitioned_ingest
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_ingest_parts.py ${VOXEL_SOURCE_DIR})
set_tests_properties(docker.partitioned_ingest PROPERTIES LABELS docker)
