# The stormslam gateway: python -m stormslam_gateway {convert,replay,live,view,info} ...
# Build from the repository root:  docker build -f gateway/Dockerfile -t stormslam-gateway .
FROM python:3.11-slim
WORKDIR /opt/stormslam
COPY gateway/requirements.lock gateway/requirements.lock
RUN pip install --no-cache-dir -r gateway/requirements.lock
COPY gateway/pyproject.toml gateway/pyproject.toml
COPY gateway/src gateway/src
RUN pip install --no-cache-dir --no-deps ./gateway
RUN useradd --create-home gateway && mkdir /data && chown gateway /data
USER gateway
WORKDIR /data
VOLUME /data
# The broker URL (with credentials) comes from the environment, never from the image.
ENV STORMSLAM_BROKER_URL=""
ENTRYPOINT ["python", "-m", "stormslam_gateway"]
CMD ["--help"]
