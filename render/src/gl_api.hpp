// gl_api.hpp: the OpenGL functions hapto::render uses, loaded through eglGetProcAddress.
//
// private to the library. one GlApi lives in each EglContext (no process-wide table), so
// two contexts on two threads never share loader state.
#pragma once

#include <string>

#include <GL/glcorearb.h>

namespace hapto::render::detail {

// X(name without the gl prefix, the same in capitals for the PFNGL...PROC type)
#define HAPTO_GL_FUNCTIONS(X)                                       \
  X(GetString, GETSTRING)                                           \
  X(GetIntegerv, GETINTEGERV)                                       \
  X(GetError, GETERROR)                                             \
  X(Viewport, VIEWPORT)                                             \
  X(ClearColor, CLEARCOLOR)                                         \
  X(ClearDepth, CLEARDEPTH)                                         \
  X(Clear, CLEAR)                                                   \
  X(Enable, ENABLE)                                                 \
  X(Disable, DISABLE)                                               \
  X(CullFace, CULLFACE)                                             \
  X(FrontFace, FRONTFACE)                                           \
  X(DepthFunc, DEPTHFUNC)                                           \
  X(DepthMask, DEPTHMASK)                                           \
  X(PolygonMode, POLYGONMODE)                                       \
  X(Finish, FINISH)                                                 \
  X(Flush, FLUSH)                                                   \
  X(GenFramebuffers, GENFRAMEBUFFERS)                               \
  X(DeleteFramebuffers, DELETEFRAMEBUFFERS)                         \
  X(BindFramebuffer, BINDFRAMEBUFFER)                               \
  X(FramebufferRenderbuffer, FRAMEBUFFERRENDERBUFFER)               \
  X(CheckFramebufferStatus, CHECKFRAMEBUFFERSTATUS)                 \
  X(GenRenderbuffers, GENRENDERBUFFERS)                             \
  X(DeleteRenderbuffers, DELETERENDERBUFFERS)                       \
  X(BindRenderbuffer, BINDRENDERBUFFER)                             \
  X(RenderbufferStorage, RENDERBUFFERSTORAGE)                       \
  X(RenderbufferStorageMultisample, RENDERBUFFERSTORAGEMULTISAMPLE) \
  X(BlitFramebuffer, BLITFRAMEBUFFER)                               \
  X(FramebufferTexture2D, FRAMEBUFFERTEXTURE2D)                     \
  X(DrawBuffer, DRAWBUFFER)                                         \
  X(ReadBuffer, READBUFFER)                                         \
  X(ReadPixels, READPIXELS)                                         \
  X(PixelStorei, PIXELSTOREI)                                       \
  X(GenBuffers, GENBUFFERS)                                         \
  X(DeleteBuffers, DELETEBUFFERS)                                   \
  X(BindBuffer, BINDBUFFER)                                         \
  X(BufferData, BUFFERDATA)                                         \
  X(BufferSubData, BUFFERSUBDATA)                                   \
  X(MapBufferRange, MAPBUFFERRANGE)                                 \
  X(UnmapBuffer, UNMAPBUFFER)                                       \
  X(FenceSync, FENCESYNC)                                           \
  X(ClientWaitSync, CLIENTWAITSYNC)                                 \
  X(DeleteSync, DELETESYNC)                                         \
  X(GenVertexArrays, GENVERTEXARRAYS)                               \
  X(DeleteVertexArrays, DELETEVERTEXARRAYS)                         \
  X(BindVertexArray, BINDVERTEXARRAY)                               \
  X(EnableVertexAttribArray, ENABLEVERTEXATTRIBARRAY)               \
  X(VertexAttribPointer, VERTEXATTRIBPOINTER)                       \
  X(CreateShader, CREATESHADER)                                     \
  X(ShaderSource, SHADERSOURCE)                                     \
  X(CompileShader, COMPILESHADER)                                   \
  X(GetShaderiv, GETSHADERIV)                                       \
  X(GetShaderInfoLog, GETSHADERINFOLOG)                             \
  X(DeleteShader, DELETESHADER)                                     \
  X(CreateProgram, CREATEPROGRAM)                                   \
  X(AttachShader, ATTACHSHADER)                                     \
  X(LinkProgram, LINKPROGRAM)                                       \
  X(GetProgramiv, GETPROGRAMIV)                                     \
  X(GetProgramInfoLog, GETPROGRAMINFOLOG)                           \
  X(DeleteProgram, DELETEPROGRAM)                                   \
  X(UseProgram, USEPROGRAM)                                         \
  X(GetUniformLocation, GETUNIFORMLOCATION)                         \
  X(Uniform1i, UNIFORM1I)                                           \
  X(Uniform1f, UNIFORM1F)                                           \
  X(Uniform3fv, UNIFORM3FV)                                         \
  X(Uniform4fv, UNIFORM4FV)                                         \
  X(UniformMatrix3fv, UNIFORMMATRIX3FV)                             \
  X(UniformMatrix4fv, UNIFORMMATRIX4FV)                             \
  X(GenTextures, GENTEXTURES)                                       \
  X(DeleteTextures, DELETETEXTURES)                                 \
  X(BindTexture, BINDTEXTURE)                                       \
  X(ActiveTexture, ACTIVETEXTURE)                                   \
  X(TexImage2D, TEXIMAGE2D)                                         \
  X(TexSubImage2D, TEXSUBIMAGE2D)                                   \
  X(TexParameteri, TEXPARAMETERI)                                   \
  X(GenerateMipmap, GENERATEMIPMAP)                                 \
  X(DrawElements, DRAWELEMENTS)                                     \
  X(DrawArrays, DRAWARRAYS)

struct GlApi {
#define HAPTO_GL_MEMBER(name, NAME) PFNGL##NAME##PROC name = nullptr;
  HAPTO_GL_FUNCTIONS(HAPTO_GL_MEMBER)
#undef HAPTO_GL_MEMBER
};

// every function of the list, or RenderUnavailable naming the first one missing. needs an
// EGL display to have been initialised (eglGetProcAddress may need a current context on
// some drivers, so load after eglMakeCurrent).
GlApi load_gl_api();

// "GL_INVALID_OPERATION (0x0502)" and the like
std::string gl_error_name(GLenum error);

// throws std::runtime_error "<where>: GL_..." if glGetError reports an error
void check_gl(const GlApi& gl, const char* where);

}  // namespace hapto::render::detail
