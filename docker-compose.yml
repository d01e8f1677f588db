# The whole stack: the router and one container per service, all from one image.
# Containers talk over the compose network, so remote endpoints are allowed explicitly.
# Start with:  HRI_WEB_TOKEN=$(openssl rand -hex 16) docker compose up
x-service: &service
  image: hri-supervision:latest
  build: .
  restart: unless-stopped
  environment: &env
    HRI_NAMESPACE: ${HRI_NAMESPACE:-hri}
    HRI_CONNECT: '["tcp/router:7447"]'
    HRI_LISTEN: '["tcp/0.0.0.0:7447"]'
    HRI_ALLOW_REMOTE: "1"
    HRI_SCENARIO: ${HRI_SCENARIO:-sally_anne}
    HRI_TIME_MODE: realtime
    HRI_DATA_DIR: /data
  volumes:
    - hri-data:/data
  depends_on:
    router:
      condition: service_healthy

services:
  router:
    image: hri-supervision:latest
    build: .
    restart: unless-stopped
    command: ["router"]
    environment: *env
    healthcheck:
      test: ["CMD", "hri", "status", "--timeout", "1"]
      interval: 5s
      timeout: 5s
      retries: 10

  sim:
    <<: *service
    command: ["service", "sim"]
    healthcheck:
      test: ["CMD", "hri", "status", "sim", "--timeout", "1"]
      interval: 5s
      timeout: 5s
      retries: 10

  situation_assessment:
    <<: *service
    command: ["service", "situation_assessment"]
    healthcheck:
      test: ["CMD", "hri", "status", "situation_assessment", "--timeout", "1"]
      interval: 5s
      timeout: 5s
      retries: 10

  belief_management:
    <<: *service
    command: ["service", "belief_management"]
    healthcheck:
      test: ["CMD", "hri", "status", "belief_management", "--timeout", "1"]
      interval: 5s
      timeout: 5s
      retries: 10

  intention_recognition:
    <<: *service
    command: ["service", "intention_recognition"]
    healthcheck:
      test: ["CMD", "hri", "status", "intention_recognition", "--timeout", "1"]
      interval: 5s
      timeout: 5s
      retries: 10

  goal_management:
    <<: *service
    command: ["service", "goal_management"]
    healthcheck:
      test: ["CMD", "hri", "status", "goal_management", "--timeout", "1"]
      interval: 5s
      timeout: 5s
      retries: 10

  plan_management:
    <<: *service
    command: ["service", "plan_management"]
    healthcheck:
      test: ["CMD", "hri", "status", "plan_management", "--timeout", "1"]
      interval: 5s
      timeout: 5s
      retries: 10

  task_execution:
    <<: *service
    command: ["service", "task_execution"]
    healthcheck:
      test: ["CMD", "hri", "status", "task_execution", "--timeout", "1"]
      interval: 5s
      timeout: 5s
      retries: 10

  guide:
    <<: *service
    command: ["service", "guide"]
    healthcheck:
      test: ["CMD", "hri", "status", "guide", "--timeout", "1"]
      interval: 5s
      timeout: 5s
      retries: 10

  recorder:
    <<: *service
    command: ["service", "recorder", "--output", "/data/recording.mcap"]
    healthcheck:
      test: ["CMD", "hri", "status", "recorder", "--timeout", "1"]
      interval: 5s
      timeout: 5s
      retries: 10

  web:
    <<: *service
    command: ["service", "web"]
    environment:
      <<: *env
      HRI_WEB_HOST: 0.0.0.0
      HRI_WEB_TOKEN: ${HRI_WEB_TOKEN:?set HRI_WEB_TOKEN (16+ characters) to expose the tablet}
    ports:
      - "127.0.0.1:8000:8000"
    healthcheck:
      test: ["CMD", "hri", "status", "web", "--timeout", "1"]
      interval: 5s
      timeout: 5s
      retries: 10

volumes:
  hri-data: {}
