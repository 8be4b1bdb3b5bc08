# spinedose: build the deployed binary (the `dist` profile: release with fat LTO, see Cargo.toml), run it on a
# slim base. The dashboard and the migrations
# (migrations/sqlite and migrations/postgres, read by sqlx::migrate! at compile time) are embedded, so the
# whole tree is copied; .dockerignore keeps target/ and data/ out.
FROM rust:1.94-bookworm AS build
WORKDIR /src
COPY . .
RUN cargo build --profile dist --locked --bin spinedose

FROM debian:bookworm-slim
# ca-certificates: the S3 client verifies https endpoints against the system's roots; curl: healthchecks
# of /readyz (compose.yaml).
RUN apt-get update && apt-get install -y --no-install-recommends ca-certificates curl \
    && rm -rf /var/lib/apt/lists/*
RUN useradd --system --home-dir /data spinedose && mkdir -p /data && chown spinedose /data
COPY --from=build /src/target/dist/spinedose /usr/local/bin/spinedose
USER spinedose
ENV SPINEDOSE_BIND=0.0.0.0:8080 SPINEDOSE_DATA_DIR=/data
VOLUME /data
EXPOSE 8080
# The first start prints the initial API key and writes it to /data/initial-api-key.
ENTRYPOINT ["spinedose"]
CMD ["serve"]
