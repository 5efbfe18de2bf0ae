target_sources(heritage_study PRIVATE
  population.cpp
  trial_runner.cpp
  response_model.cpp
  simulate.cpp
)
