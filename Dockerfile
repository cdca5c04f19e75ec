# The UKC service: slim, non-root, with a health check.
FROM python:3.11-slim AS build
WORKDIR /src
COPY pyproject.toml README.md ./
COPY solver ./solver
COPY app ./app
COPY migrations ./migrations
RUN pip install --no-cache-dir --prefix=/install ".[postgres]"

FROM python:3.11-slim
ENV PYTHONUNBUFFERED=1 UKC_HOST=0.0.0.0 UKC_PORT=8000 UKC_DATA_DIR=/data \
    OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1
COPY --from=build /install /usr/local
RUN useradd --system --uid 10001 --home /data ukc && mkdir -p /data && chown ukc /data
USER ukc
WORKDIR /data
EXPOSE 8000
# The API's health check; a worker container (`ukc worker`) replaces it with `ukc worker --check`
# (see docker-compose.yml).
HEALTHCHECK --interval=30s --timeout=5s --start-period=20s --retries=3 \
  CMD python -c "import urllib.request,sys; sys.exit(0 if urllib.request.urlopen('http://127.0.0.1:8000/healthz', timeout=4).status == 200 else 1)"
CMD ["ukc", "serve"]
