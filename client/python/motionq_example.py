#!/usr/bin/env python3
"""Upload a motion clip to motionq-server, then find the stored clips most like it.

A starting point for a clinic's own tool. Needs Debian's python3-grpcio and the stubs that
`python3 -m grpc_tools.protoc` generates from proto/motionq/v1/*.proto (the build writes them
to build/client/python/generated; put that folder on PYTHONPATH).

    PYTHONPATH=build/client/python/generated python3 client/python/motionq_example.py \
        --server 127.0.0.1:50051 --asf 07.asf --amc 07_01.amc --label walk

Against a secured server add --token (a write token: it uploads), --ca-file (the CA that
signed the server's certificate) and, for mutual TLS, --cert and --key.
"""
import argparse
import os
import sys

import grpc

from motionq.v1 import common_pb2, ingest_pb2, ingest_pb2_grpc, query_pb2, query_pb2_grpc

CHUNK_BYTES = 64 * 1024
SYMBOLS = ["null", "T", "A", "L", "TA", "TL", "AL", "TAL"]


def upload_requests(metadata, amc_path):
    """The metadata first, then the AMC file in chunks, read as they are sent."""
    yield ingest_pb2.UploadClipRequest(metadata=metadata)
    with open(amc_path, "rb") as amc:
        while chunk := amc.read(CHUNK_BYTES):
            yield ingest_pb2.UploadClipRequest(amc_chunk=chunk)


def open_channel(args):
    """A TLS channel when a CA file is given, plaintext otherwise."""
    if not args.ca_file:
        return grpc.insecure_channel(args.server)

    def read(path):
        with open(path, "rb") as f:
            return f.read()

    credentials = grpc.ssl_channel_credentials(
        root_certificates=read(args.ca_file),
        private_key=read(args.key) if args.key else None,
        certificate_chain=read(args.cert) if args.cert else None)
    return grpc.secure_channel(args.server, credentials)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--server", default=os.environ.get("MOTIONQ_SERVER", "127.0.0.1:50051"))
    parser.add_argument("--asf", required=True, help="ASF skeleton file")
    parser.add_argument("--amc", required=True, help="AMC motion file")
    parser.add_argument("--label", default="", help="category label, e.g. walk")
    parser.add_argument("-k", type=int, default=5, help="number of similar clips")
    parser.add_argument("--timeout", type=float, default=30, help="seconds per call")
    parser.add_argument("--token", default=os.environ.get("MOTIONQ_TOKEN", ""),
                        help="bearer token (default: $MOTIONQ_TOKEN)")
    parser.add_argument("--ca-file", default=os.environ.get("MOTIONQ_CA_FILE", ""),
                        help="PEM CA of the server's certificate: use TLS")
    parser.add_argument("--cert", default="", help="client certificate (PEM) for mutual TLS")
    parser.add_argument("--key", default="", help="client private key (PEM) for mutual TLS")
    args = parser.parse_args()
    if bool(args.cert) != bool(args.key):
        parser.error("--cert and --key go together")
    if args.cert and not args.ca_file:
        parser.error("--cert/--key need --ca-file")
    metadata = [("authorization", f"Bearer {args.token}")] if args.token else None

    with open(args.asf, encoding="utf-8", newline="") as asf:
        asf_text = asf.read()
    clip_metadata = ingest_pb2.ClipMetadata(name=os.path.basename(args.amc), asf_text=asf_text,
                                            fps=120, label=args.label)

    with open_channel(args) as channel:
        ingest = ingest_pb2_grpc.IngestServiceStub(channel)
        query = query_pb2_grpc.QueryServiceStub(channel)
        try:
            clip = ingest.UploadClip(upload_requests(clip_metadata, args.amc),
                                     timeout=args.timeout, metadata=metadata)
            runs = " ".join(f"{SYMBOLS[r.symbol]}({r.length})" for r in clip.symbols)
            print(f"uploaded clip {clip.clip_id} ({'new' if clip.created else 'already stored'}):"
                  f" {clip.frame_count} frames, symbols {runs}")

            options = query_pb2.SearchOptions(top_k=args.k, metric=common_pb2.METRIC_CHI_SQUARE)
            result = query.SearchById(
                query_pb2.SearchByIdRequest(clip_id=clip.clip_id, options=options),
                timeout=args.timeout, metadata=metadata)
        except grpc.RpcError as error:
            print(f"motionq: {error.code().name}: {error.details()}", file=sys.stderr)
            return 10 + error.code().value[0]

    print(f"{'rank':>4}  {'id':>4}  {'name':<16} {'label':<10} {'distance':>10}")
    for rank, hit in enumerate(result.hits, start=1):
        print(f"{rank:>4}  {hit.clip_id:>4}  {hit.name:<16} {hit.label:<10} {hit.distance:>10.6f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
