// A gRPC MessageAllocator that puts a callback method's request and response on one protobuf
// arena per call, whose first block lives inside the holder: a response of many small
// sub-messages (a search's hits, each with its histogram) is then built without a malloc per
// sub-message, and freed in one piece when gRPC releases the holder.
//
// Thread safety: AllocateMessages may be called from any thread; each holder belongs to one call.
#ifndef MOTIONQ_SERVER_INTERNAL_ARENA_MESSAGE_ALLOCATOR_H_
#define MOTIONQ_SERVER_INTERNAL_ARENA_MESSAGE_ALLOCATOR_H_

#include <google/protobuf/arena.h>
#include <grpcpp/support/message_allocator.h>

#include <cstddef>

namespace motionq::server::internal {

// `kInlineBytes`: the arena's first block; a call that needs more gets further blocks from the
// heap, as any arena does.
template <typename Request, typename Response, std::size_t kInlineBytes = 4096>
class ArenaMessageAllocator final : public grpc::MessageAllocator<Request, Response> {
 public:
  grpc::MessageHolder<Request, Response>* AllocateMessages() override { return new Holder(); }

 private:
  class Holder final : public grpc::MessageHolder<Request, Response> {
   public:
    Holder() : arena_(InlineBlock(block_)) {
      this->set_request(google::protobuf::Arena::CreateMessage<Request>(&arena_));
      this->set_response(google::protobuf::Arena::CreateMessage<Response>(&arena_));
    }
    void Release() override { delete this; }

   private:
    static google::protobuf::ArenaOptions InlineBlock(char* block) {
      google::protobuf::ArenaOptions options;
      options.initial_block = block;
      options.initial_block_size = kInlineBytes;
      return options;
    }

    alignas(std::max_align_t) char block_[kInlineBytes];
    google::protobuf::Arena arena_;  // declared after block_: destroyed before it
  };
};

}  // namespace motionq::server::internal

#endif  // MOTIONQ_SERVER_INTERNAL_ARENA_MESSAGE_ALLOCATOR_H_
