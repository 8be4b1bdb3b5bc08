# spinedose: build the release binary, run it on a slim base. The dashboard and migrations are embedded.
FROM rust:1.94-bookworm AS build
WORKDIR /src
COPY . .
RUN cargo build --release --locked --bin spinedose

FROM debian:bookworm-slim
RUN useradd --system --home-dir /data spinedose && mkdir -p /data && chown spinedose /data
COPY --from=build /src/target/release/spinedose /usr/local/bin/spinedose
USER spinedose
ENV SPINEDOSE_BIND=0.0.0.0:8080 SPINEDOSE_DATA_DIR=/data
VOLUME /data
EXPOSE 8080
# The first start prints the initial API key and writes it to /data/initial-api-key.
ENTRYPOINT ["spinedose"]
CMD ["serve"]
